// Daemon: builds everything up front, runs the three workers, supervises them.
#include "cfear/daemon/daemon.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "cfear/capture/capture_source.hpp"
#include "cfear/daemon/events.hpp"
#include "cfear/daemon/notify.hpp"
#include "cfear/version.hpp"
#include "shared.hpp"

namespace cfear::daemon {

Shared::Shared(const DaemonConfig& c)
    : config(c),
      // The ring has one slot more than its capacity (one is always empty), each with its own bins.
      arena((static_cast<std::size_t>(c.capacity.ring_scans) * c.capacity.max_azimuths + 1) * c.capacity.max_bins),
      azimuths(static_cast<std::size_t>(c.capacity.ring_scans) * c.capacity.max_azimuths,
               [this, &c](AzimuthSlot& slot, std::size_t i) { slot.bins = arena.data() + i * c.capacity.max_bins; }),
      results(16),
      rx_events(256),
      odometry_events(256) {}

namespace {

// The supervisor's tick: events, STATUS and watchdog pings are due on 50 ms boundaries at
// worst, unless an interval configured shorter needs a finer tick.
constexpr std::int64_t kMaxTickNs = 50'000'000;

std::string ms(std::int64_t ns) {
  return fmt::format("{:.1f}ms", static_cast<double>(ns) * 1e-6);
}

void apply_realtime(std::thread& t, const char* name, const RealtimeConfig& rt) {
  if (rt.priority > 0) {
    sched_param p{};
    p.sched_priority = static_cast<int>(rt.priority);
    if (const int err = pthread_setschedparam(t.native_handle(), SCHED_FIFO, &p); err != 0)
      throw StartError(fmt::format("realtime.priority = {}: SCHED_FIFO for the {} thread not permitted: {} "
                                   "(needs CAP_SYS_NICE or LimitRTPRIO= in the unit)",
                                   rt.priority, name, std::strerror(err)));
  }
  if (rt.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(rt.cpu), &set);
    if (const int err = pthread_setaffinity_np(t.native_handle(), sizeof set, &set); err != 0)
      throw StartError(fmt::format("realtime.cpu = {}: cannot pin the {} thread: {}", rt.cpu, name, std::strerror(err)));
  }
}

// radar.source = "capture": checks the file the way `cfear replay --capture` reads it (so a
// missing, empty or non-radar file is a start-up error), then opens its byte stream.
std::unique_ptr<cfear::capture::ByteStream> open_capture(const DaemonConfig& config) {
  const std::string& path = config.radar.capture;
  try {
    cfear::capture::CaptureOptions options;
    options.radar_port = config.radar.port;
    const cfear::capture::CaptureSource probe(path, options);
    if (probe.assumed_configuration())
      throw StartError("radar.capture " + path +
                       ": no configuration message before the first FFT packet (a capture begun mid-stream); "
                       "cfeard needs the radar's configuration (cfear replay --capture can assume one)");
    return cfear::capture::open_byte_stream(path, config.radar.port);
  } catch (const cfear::datasets::SourceError& e) {
    throw StartError(std::string("radar.capture: ") + e.what());
  }
}

}  // namespace

struct Daemon::Impl {
  explicit Impl(DaemonConfig c, DaemonOptions options)
      : config(std::move(c)), shared(config) {
    OutputResources res;
    cfear::can::SinkOptions sink_options;
    sink_options.candump_interface = config.can.candump_interface;
    for (const std::string& spec : config.can.sinks) {
      try {
        res.sinks.push_back(cfear::can::make_sink(spec, sink_options));
      } catch (const cfear::can::SinkError& e) {
        throw StartError(std::string("can.sinks: ") + e.what());
      }
    }
    for (auto& sink : options.extra_sinks) res.sinks.push_back(std::move(sink));
    if (options.gpio != nullptr) {
      res.gpio = options.gpio;
    } else if (config.gpio.enabled) {
      try {
        gpio = cfear::gpio::open_gpiod(config.gpio.chip, config.gpio.heartbeat_line, config.gpio.fault_line);
      } catch (const cfear::gpio::GpioError& e) {
        throw StartError(e.what());
      }
      res.gpio = gpio.get();
    } else {
      gpio = std::make_unique<cfear::gpio::NullOutputs>();
      res.gpio = gpio.get();
    }
    if (!config.pose_file.path.empty()) {
      try {
        res.pose_file = std::make_unique<PoseFile>(
            config.pose_file.path, config.pose_file.format == "kitti" ? PoseFile::Format::Kitti : PoseFile::Format::Tum);
      } catch (const std::runtime_error& e) {
        throw StartError(e.what());
      }
    }
    rx = config.radar.from_capture() ? make_capture_rx_worker(shared, open_capture(config)) : make_rx_worker(shared);
    shared.lossless.store(config.radar.lossless());
    odometry = make_odometry_worker(shared);
    output = make_output_worker(shared, std::move(res));
  }

  std::string status_line() const {
    const Counters& c = shared.counters;
    return fmt::format(
        "{} scans={} processed={} dropped={} (incomplete {}, overflow {}, over-budget {}, invalid {}) "
        "latency p50={} p99={} proc={} connects={} can-dropped={}",
        to_string(c.radar_state.load()), c.scans_seen(), c.processed.load(), c.dropped(),
        c.dropped_incomplete.load(), c.overflow(), c.dropped_over_budget.load(),
        c.dropped_invalid.load(), ms(c.latency_p50_ns.load()), ms(c.latency_p99_ns.load()),
        ms(c.last_processing_ns.load()), c.connects.load(), c.can_frames_dropped.load()) +
           " radar-health=" + describe(radar_health_now(mono_ns()));
  }

  RadarHealthSnapshot radar_health_now(std::int64_t now) const {
    return shared.radar_health.read(now, static_cast<std::int64_t>(config.radar.health_timeout_ms) * 1'000'000);
  }

  // Logs the radar's health when its verdict changes, and repeats a bad one at most once per
  // log.repeat_interval_ms.
  void log_radar_health(spdlog::logger& log, std::int64_t now) {
    const RadarHealthSnapshot h = radar_health_now(now);
    const int verdict = !h.known ? 0 : h.unhealthy() ? 3 : h.status == cfear::can::RadarHealth::Warning ? 2 : 1;
    const bool bad = verdict >= 2;
    const auto repeat_ns = static_cast<std::int64_t>(config.log.repeat_interval_ms) * 1'000'000;
    if (verdict != last_health_verdict_) {
      last_health_verdict_ = verdict;
      last_health_log_ns_ = now;  // a change is logged at once and restarts the repeat interval
      if (bad) log.warn("radar health: {}", describe(h));
      else log.info("radar health: {}", describe(h));
    } else if (bad && now - last_health_log_ns_ >= repeat_ns) {
      last_health_log_ns_ = now;
      log.warn("radar health: {} (still)", describe(h));
    }
  }

  // The name of a thread whose heartbeat is older than the stall timeout, or nullptr.
  const char* stalled(std::int64_t now) const {
    const std::int64_t limit = static_cast<std::int64_t>(config.supervision.stall_timeout_ms) * 1'000'000;
    if (now - shared.rx_beat.last_ns.load() > limit) return "rx";
    if (now - shared.odometry_beat.last_ns.load() > limit) return "odometry";
    if (now - shared.output_beat.last_ns.load() > limit) return "output";
    return nullptr;
  }

  void join() {
    shared.stop.store(true);
    for (std::thread* t : {&rx_thread, &odometry_thread, &output_thread})
      if (t->joinable()) t->join();
  }

  int run() {
    if (config.realtime.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      throw StartError(fmt::format("realtime.lock_memory: mlockall failed: {} (needs CAP_IPC_LOCK or "
                                   "LimitMEMLOCK=infinity in the unit)", std::strerror(errno)));
    // Touch spdlog's registry before any worker can: the output thread logs directly, and the
    // registry's lazy construction inside the (uninstrumented) shared library must happen-before
    // the threads exist, or TSan sees the first log call race with it.
    auto& log = *spdlog::default_logger();
    const std::int64_t t0 = mono_ns();
    for (Heartbeat* h : {&shared.rx_beat, &shared.odometry_beat, &shared.output_beat}) h->last_ns.store(t0);
    rx_thread = std::thread([this] { rx->run(); });
    odometry_thread = std::thread([this] { odometry->run(); });
    output_thread = std::thread([this] { output->run(); });
    pthread_setname_np(rx_thread.native_handle(), "cfeard-rx");
    pthread_setname_np(odometry_thread.native_handle(), "cfeard-odometry");
    pthread_setname_np(output_thread.native_handle(), "cfeard-output");
    try {
      apply_realtime(rx_thread, "rx", config.realtime);
      apply_realtime(odometry_thread, "odometry", config.realtime);
    } catch (...) {
      join();
      throw;
    }

    RateLimiter limiter(static_cast<std::int64_t>(config.log.repeat_interval_ms) * 1'000'000);
    RateLimiter stall_limiter(static_cast<std::int64_t>(config.log.repeat_interval_ms) * 1'000'000);
    const std::int64_t status_ns = static_cast<std::int64_t>(config.supervision.status_interval_ms) * 1'000'000;
    const std::int64_t ping_ns = notifier.watchdog_ns() / 2;
    const std::string input =
        config.radar.from_capture()
            ? fmt::format("capture {} at {}", config.radar.capture,
                          config.radar.capture_speed > 0 ? fmt::format("{}x real time", config.radar.capture_speed)
                                                         : std::string("full speed"))
            : fmt::format("radar {}:{}", config.radar.address, config.radar.port);
    log.info("cfeard {} ({}) started: {}, preset {}, {} CAN sink(s), watchdog {}", kVersion, kSourceRevision, input,
             config.estimator.preset,
             config.can.sinks.size(), ping_ns > 0 ? ms(notifier.watchdog_ns()) : std::string("off"));
    // Up and publishing status: the radar's presence is a state, not a start condition.
    notifier.status(status_line());
    notifier.ready();
    std::int64_t next_status = t0 + status_ns, next_ping = t0, next_log = t0 + 10 * status_ns;
    const bool exit_at_end = config.radar.from_capture() && config.radar.exit_at_end;
    std::int64_t tick_ns = std::min(kMaxTickNs, status_ns / 2);
    if (ping_ns > 0) tick_ns = std::min(tick_ns, ping_ns / 2);
    tick_ns = std::max<std::int64_t>(tick_ns, 5'000'000);
    while (!stop_requested.load()) {
      if (exit_at_end && shared.output_done.load(std::memory_order_acquire)) break;  // capture fully replayed
      sleep_ns(tick_ns);
      const std::int64_t now = mono_ns();
      drain_events(shared.rx_events, limiter, log, now);
      drain_events(shared.odometry_events, limiter, log, now);
      log_radar_health(log, now);
      if (now >= next_status) {
        notifier.status(status_line());
        next_status = now + status_ns;
      }
      if (now >= next_log) {
        log.info("status: {}", status_line());
        next_log = now + 10 * status_ns;
      }
      if (ping_ns > 0 && now >= next_ping) {
        if (const char* name = stalled(now)) {
          shared.counters.supervisor_stalls.fetch_add(1, std::memory_order_relaxed);
          std::uint64_t suppressed = 0;
          if (stall_limiter.allow(0, now, suppressed))
            log.error("{} thread stalled for more than {} ms: withholding the watchdog ping", name,
                      config.supervision.stall_timeout_ms);
        } else {
          notifier.watchdog();
        }
        next_ping = now + ping_ns;
      }
    }
    notifier.stopping();
    join();
    const std::int64_t now = mono_ns();
    drain_events(shared.rx_events, limiter, log, now);
    drain_events(shared.odometry_events, limiter, log, now);
    log.info("cfeard stopped: {}", status_line());
    log.flush();
    return shared.input_failed.load() ? 1 : 0;
  }

  DaemonConfig config;
  Shared shared;
  Notifier notifier;
  int last_health_verdict_ = 0;  // 0 unknown, 1 healthy, 2 warning, 3 unhealthy (log_radar_health)
  std::int64_t last_health_log_ns_ = 0;
  std::unique_ptr<cfear::gpio::Outputs> gpio;
  std::unique_ptr<Worker> rx, odometry, output;
  std::thread rx_thread, odometry_thread, output_thread;
  std::atomic<bool> stop_requested{false};
};

Daemon::Daemon(DaemonConfig config, DaemonOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(options))) {}

Daemon::~Daemon() { impl_->join(); }

int Daemon::run() { return impl_->run(); }
void Daemon::request_stop() noexcept { impl_->stop_requested.store(true); }
const Counters& Daemon::counters() const noexcept { return impl_->shared.counters; }
DaemonHooks& Daemon::hooks() noexcept { return impl_->shared.hooks; }
std::string Daemon::status_line() const { return impl_->status_line(); }

}  // namespace cfear::daemon
