#pragma once
// Counters shared by the daemon's threads. Each counter has one writer thread; readers
// (supervisor: STATUS, log, CAN status) see relaxed snapshots. Together they account for
// every scan: scans_seen() == processed + every dropped_* counter.
#include <atomic>
#include <cstdint>

namespace cfear::daemon {

enum class RadarState : std::uint8_t {
  Connecting,     // no connection yet, or reconnecting (back-off)
  WaitingConfig,  // connected, no configuration message yet
  Streaming,      // configuration accepted, start-FFT sent
  Lost,           // connection ended or radar silent; reconnecting
  Fault,          // radar configuration beyond capacities: not usable
};
const char* to_string(RadarState state) noexcept;

using Counter = std::atomic<std::uint64_t>;

struct Counters {
  // rx thread
  Counter connects{0}, connect_failures{0}, disconnects{0}, silences{0};
  Counter configs_accepted{0}, configs_rejected{0};
  Counter azimuths_received{0}, ring_full_azimuths{0};
  Counter rotations_lost_rx{0};  // rotations of which no azimuth fitted into the ring (overflow drops)
  Counter messages_rejected{0}, garbage_bytes{0}, resyncs{0};
  Counter fft_before_config{0}, fft_over_capacity{0};
  Counter fft_16bit{0};  // 16-bit FFT packets (type 31), reduced to their top 8 bits and used
  Counter health_messages{0}, health_rejected{0};  // Health (type 40) decoded / undecodable
  Counter config_protobuf_problems{0};  // ConfigurationData undecodable, or bin size disagreeing
  std::atomic<std::uint64_t> bin_size_pm{0};   // bin size in use (picometres), 0 before a configuration
  std::atomic<bool> bin_size_from_protobuf{false};  // ...taken from ConfigurationData.rangeresolutionmetres
  // odometry thread: every finished rotation lands in exactly one of these
  Counter processed{0};
  Counter dropped_incomplete{0}, dropped_overflow{0}, dropped_over_budget{0}, dropped_invalid{0};
  Counter duplicates{0}, late_azimuths{0}, out_of_order{0}, sweep_resets{0}, estimator_resets{0};
  Counter events_lost{0};
  std::atomic<std::int64_t> last_processing_ns{0}, max_processing_ns{0};
  // output thread
  Counter sets_published{0}, status_sets{0};
  Counter can_frames_written{0}, can_frames_dropped{0}, can_errors{0};
  Counter pose_file_errors{0};  // pose lines that could not be written (full disk, I/O error)
  std::atomic<std::int64_t> latency_p50_ns{0}, latency_p99_ns{0}, latency_max_ns{0};

  // supervisor: watchdog checks that found a thread without a heartbeat (ping withheld)
  Counter supervisor_stalls{0};

  std::atomic<RadarState> radar_state{RadarState::Connecting};

  std::uint64_t dropped() const noexcept {
    return dropped_incomplete.load() + overflow() + dropped_over_budget.load() + dropped_invalid.load();
  }
  // Scans dropped because the pipeline was behind: in the odometry thread or already in rx.
  std::uint64_t overflow() const noexcept { return dropped_overflow.load() + rotations_lost_rx.load(); }
  std::uint64_t scans_seen() const noexcept { return processed.load() + dropped(); }
};

}  // namespace cfear::daemon
