#pragma once
// A fake Navtech radar: a Colossus TCP server that streams scans from any RadarSource.
// On connect a client gets the configuration message, then a keep-alive about once a second;
// after it sends start_fft_data (version 0 or 1; start_non_contour_fft_data 140 alike) it gets
// FFT packets until stop_fft_data or disconnect; after start_health_msgs (23) a Health message
// at once and then once per health_interval_ms, until stop_health_msgs (24). All streaming clients share one broadcast; production pauses while none streams.
// Every message goes out in one send(); a client too slow to keep up is dropped (real-time
// pacing) or waited for (as-fast-as-possible pacing). Single-threaded: run() is a poll loop.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "cfear/datasets/radar_source.hpp"
#include "cfear/serve/radar_health.hpp"

namespace cfear::serve {

// Fault injection, counted in FFT packets produced since start (1-based). 0 = off.
struct Faults {
  std::uint64_t drop_after = 0;       // after packet N, close every client connection (once)
  std::uint64_t garbage_every = 0;    // before every Nth packet, send junk bytes
  std::uint64_t truncate_at = 0;      // packet N is cut short (its header still says full length)
  std::uint64_t stall_at = 0;         // after packet N, send nothing (not even keep-alives) …
  std::uint32_t stall_ms = 2000;      // … for this long (once)
  std::uint64_t starve_at = 0;        // after packet N, the process is not scheduled (a loaded
  std::uint32_t starve_ms = 1500;     // machine): it neither sends nor reads for this long (once)
  std::uint64_t reset_sweep_at = 0;   // the sweep counter restarts at 0 at packet N (radar restart)
  std::uint64_t duplicate_every = 0;  // every Nth packet is sent twice
  std::uint64_t reorder_every = 0;    // every Nth packet is sent after the one following it
  std::uint64_t clock_step_at = 0;    // from packet N on, the radar's clock is stepped (NTP, GPS lock) …
  std::int64_t clock_step_ms = 0;     // … by this much, forwards or backwards (once)
};

struct FakeRadarOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 6317;          // 0 = any free port (see FakeRadar::port())
  bool realtime = true;               // false: as fast as the clients read
  double speed = 1.0;                 // real-time factor (2 = twice as fast)
  bool loop = false;                  // restart the source at its end (stamps keep increasing)
  bool restamp = false;               // stamp packets with the wall clock instead of the source
  std::int64_t stamp_origin_ns = 0;   // restamp: the first slot's stamp instead of the wall clock (0 = off)
  std::uint64_t max_scans = 0;        // per pass over the source; 0 = all
  std::uint32_t max_clients = 3;      // as a real radar
  std::uint32_t keep_alive_ms = 1000;
  std::size_t client_queue_limit = 8u << 20;  // real-time: a client further behind is dropped
  Faults faults;
  HealthFaults health_faults;         // what the Health messages report (radar_health.hpp)
  std::uint32_t health_interval_ms = 1000;  // Health period for clients that sent 23
  std::function<void(const std::string&)> log;  // default: stderr
};

struct FakeRadarStats {
  std::uint64_t clients_accepted = 0;
  std::uint64_t clients_refused = 0;   // over max_clients
  std::uint64_t clients_dropped_slow = 0;
  std::uint64_t scans = 0;             // scans read from the source
  std::uint64_t packets = 0;           // FFT packets produced (broadcast once each)
  // Per connection, the scans of which it was sent at least one packet, summed over connections:
  // what a client that lost nothing counts as rotations seen (a scan split by a reconnect counts
  // once on each connection).
  std::uint64_t scans_delivered = 0;
  std::int64_t last_stamp_ns = 0;      // the newest FFT packet's stamp (clock steps included)
  std::uint64_t bytes_unsent_at_stop = 0;  // still queued for a client after the stop's drain
  std::uint64_t keep_alives = 0;
  std::uint64_t health_messages = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t loops = 0;
  std::uint64_t faults_injected = 0;
};

class FakeRadar {
 public:
  using SourceFactory = std::function<std::unique_ptr<datasets::RadarSource>()>;
  // Opens the source (once now, again per loop) and binds the listening socket.
  // Throws std::runtime_error (bind failure, …) or datasets::SourceError.
  FakeRadar(FakeRadarOptions options, SourceFactory source);
  ~FakeRadar();
  FakeRadar(const FakeRadar&) = delete;
  FakeRadar& operator=(const FakeRadar&) = delete;

  std::uint16_t port() const noexcept;
  // Serves until `stop` becomes true or the source ends (without loop; clients are closed
  // after their queued bytes are sent). Returns the stats.
  FakeRadarStats run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfear::serve
