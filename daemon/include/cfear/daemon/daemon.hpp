#pragma once
// cfeard's runtime: three worker threads and a supervisor.
//
//   rx thread        Navtech TCP -> decoder -> azimuth ring (never blocks on the ring), or a
//                    capture file (radar.source = "capture"; capture_speed 0: waits for room)
//   odometry thread  ring -> scan assembler -> cfear::Odometry -> result ring
//   output thread    result ring -> CAN sinks, pose file, GPIO
//   supervisor       (the thread calling run()) heartbeats -> sd_notify WATCHDOG/STATUS,
//                    log events of the real-time threads, stop handling
//
// Everything is allocated in the constructor; the threads allocate nothing per scan.
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfear/can/sink.hpp"
#include "cfear/daemon/config.hpp"
#include "cfear/daemon/counters.hpp"
#include "cfear/gpio/outputs.hpp"

namespace cfear::daemon {

// Start-up failed because the system does not allow what the configuration asks for
// (real-time scheduling, mlockall, a CAN sink, GPIO). cfeard exits 78 for it too.
struct StartError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DaemonOptions {
  // Extra sinks next to those in the config (tests: a sink that reports a full queue).
  std::vector<std::unique_ptr<cfear::can::Sink>> extra_sinks;
  // Overrides the GPIO outputs (tests: a FakeOutputs); not owned, must outlive the daemon.
  cfear::gpio::Outputs* gpio = nullptr;
};

// Test hooks, safe to flip from any thread.
struct DaemonHooks {
  std::atomic<bool> stall_odometry{false};  // odometry thread stops working and heartbeating
};

class Daemon {
 public:
  explicit Daemon(DaemonConfig config, DaemonOptions options = {});  // throws StartError
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Starts the threads, sends READY=1, supervises until request_stop() (or, for a capture
  // with exit_at_end, until its last scan is published); then STOPPING=1, joins the threads
  // and returns 0 (1 when the capture turned out corrupt part-way). Throws StartError if
  // real-time options fail.
  int run();
  // Async-signal-safe.
  void request_stop() noexcept;

  const Counters& counters() const noexcept;
  DaemonHooks& hooks() noexcept;
  // The one-line summary used for STATUS= and the log.
  std::string status_line() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfear::daemon
