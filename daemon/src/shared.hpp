#pragma once
// State shared by the daemon's threads (internal to daemon/src).
#include <time.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "cfear/capture/byte_stream.hpp"
#include "cfear/daemon/azimuth_slot.hpp"
#include "cfear/daemon/config.hpp"
#include "cfear/daemon/counters.hpp"
#include "cfear/daemon/daemon.hpp"
#include "cfear/daemon/doorbell.hpp"
#include "cfear/daemon/events.hpp"
#include "cfear/daemon/pose_file.hpp"
#include "cfear/daemon/radar_health.hpp"
#include "cfear/daemon/spsc_ring.hpp"
#include "cfear/result.hpp"

namespace cfear::daemon {

inline std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
inline std::int64_t mono_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }
inline std::int64_t wall_ns() noexcept { return clock_ns(CLOCK_REALTIME); }
inline void sleep_ns(std::int64_t ns) noexcept {
  timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  nanosleep(&ts, nullptr);
}

// How long an idle worker sleeps between heartbeats: every wake-up costs CPU (tens of us on a
// virtualised vehicle computer), so as long as the supervisor still sees a beat well within
// its stall timeout (a quarter of it), and at most 100 ms so stopping stays quick.
inline std::int64_t idle_wait_ns(const DaemonConfig& c) noexcept {
  const std::int64_t quarter = static_cast<std::int64_t>(c.supervision.stall_timeout_ms) * 250'000;
  return quarter < 100'000'000 ? quarter : 100'000'000;
}

// One worker's liveness: the monotonic time of its last loop iteration.
struct Heartbeat {
  alignas(kCacheLine) std::atomic<std::int64_t> last_ns{0};
  void beat() noexcept { last_ns.store(mono_ns(), std::memory_order_relaxed); }
};

// What the odometry thread hands the output thread per processed scan.
struct ScanReport {
  std::uint64_t sequence = 0;
  std::int64_t stamp_ns = 0;
  cfear::Status status = cfear::Status::Initialising;
  cfear::Pose2 pose;
  cfear::Velocity2 velocity;
  double var_x = 0, var_y = 0, var_yaw = 0;
  std::uint32_t correspondences = 0;
  double min_eigenvalue = 0;
  std::int64_t processing_ns = 0;
  std::int64_t last_recv_ns = 0;  // monotonic arrival of the scan's newest azimuth
};

struct Shared {
  explicit Shared(const DaemonConfig& config);

  const DaemonConfig& config;
  Counters counters;
  DaemonHooks hooks;
  std::atomic<bool> stop{false};
  // File source, end of input, in pipeline order (each set with release after the stage
  // before it is drained): rx pushed its last slot; odometry handled it; output published all.
  std::atomic<bool> input_ended{false}, odometry_done{false}, output_done{false};
  std::atomic<bool> input_failed{false};  // the capture became unreadable part-way
  // Nothing may be dropped for being late (a capture replayed as fast as odometry goes): rx
  // waits for ring space and odometry keeps stale scans. Set before the threads start, or by
  // rx for a capture without receive stamps.
  std::atomic<bool> lossless{false};
  Heartbeat rx_beat, odometry_beat, output_beat;
  RadarHealthBoard radar_health;        // rx -> output (CAN, GPIO), supervisor (STATUS, log)

  std::vector<std::uint8_t> arena;      // bins of every azimuth slot
  SpscRing<AzimuthSlot> azimuths;       // rx -> odometry
  SpscRing<ScanReport> results;         // odometry -> output
  Doorbell azimuths_bell;               // rx rang: a rotation (or marker) is complete in the ring
  Doorbell results_bell;                // odometry rang: a result is ready
  EventQueue rx_events, odometry_events;

  // Producer-side helpers for events: a full queue loses the event, counted.
  void rx_event(const Event& e) noexcept {
    if (!rx_events.try_push(e)) counters.events_lost.fetch_add(1, std::memory_order_relaxed);
  }
  void odometry_event(const Event& e) noexcept {
    if (!odometry_events.try_push(e)) counters.events_lost.fetch_add(1, std::memory_order_relaxed);
  }
};

inline void bump(Counter& c, std::uint64_t n = 1) noexcept { c.fetch_add(n, std::memory_order_relaxed); }

// A thread body. Constructed (allocating everything) before the threads start; run() returns
// once shared.stop is set.
class Worker {
 public:
  virtual ~Worker() = default;
  virtual void run() = 0;
};

struct OutputResources {
  std::vector<std::unique_ptr<cfear::can::Sink>> sinks;
  cfear::gpio::Outputs* gpio = nullptr;      // never null (NullOutputs when disabled)
  std::unique_ptr<PoseFile> pose_file;       // may be null
};

std::unique_ptr<Worker> make_rx_worker(Shared& shared);
std::unique_ptr<Worker> make_capture_rx_worker(Shared& shared, std::unique_ptr<cfear::capture::ByteStream> stream);
std::unique_ptr<Worker> make_odometry_worker(Shared& shared);
std::unique_ptr<Worker> make_output_worker(Shared& shared, OutputResources resources);

}  // namespace cfear::daemon
