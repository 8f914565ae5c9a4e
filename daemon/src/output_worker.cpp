// output thread: result ring -> CAN frame sets (firmware_if packer) -> every sink, pose file,
// GPIO heartbeat/fault. With no scans flowing it still sends a status-only set per cycle,
// so a consumer sees "radar lost" / "fault" instead of silence.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "cfear/can/packer.hpp"
#include "cfear/result.hpp"
#include "shared.hpp"

namespace cfear::daemon {
namespace {

namespace cc = cfear::can;
constexpr std::int64_t kCycleNs = cc::kCycleTimeMs * 1'000'000;
constexpr std::int64_t kServiceNs = 100'000'000;
constexpr std::size_t kPoseFileKey = 63;  // rate-limiter key: the last one, apart from the sinks' indices

// Latency histogram: 10 us buckets up to 100 ms, one overflow bucket.
class LatencyHistogram {
 public:
  void add(std::int64_t ns) noexcept {
    const std::int64_t b = std::clamp<std::int64_t>(ns / kBucketNs, 0, kBuckets - 1);
    ++counts_[static_cast<std::size_t>(b)];
    ++total_;
    max_ = std::max(max_, ns);
  }
  std::int64_t percentile(double p) const noexcept {
    if (total_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total_)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < counts_.size(); ++i) {
      seen += counts_[i];
      if (seen >= rank)  // bucket upper edge; the overflow bucket reports the maximum
        return i + 1 == counts_.size() ? max_ : static_cast<std::int64_t>(i + 1) * kBucketNs;
    }
    return max_;
  }
  std::int64_t max() const noexcept { return max_; }

 private:
  static constexpr std::int64_t kBucketNs = 10'000;
  static constexpr std::int64_t kBuckets = 10'001;
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t total_ = 0;
  std::int64_t max_ = 0;
};

cc::State state_of(cfear::Status s) noexcept {
  switch (s) {
    case cfear::Status::Ok: return cc::State::Ok;
    case cfear::Status::Initialising: return cc::State::Initialising;
    case cfear::Status::Degraded:
    case cfear::Status::PredictionOnly: return cc::State::Degraded;
    case cfear::Status::InvalidInput: return cc::State::Fault;
  }
  return cc::State::Fault;
}

class OutputWorker final : public Worker {
 public:
  OutputWorker(Shared& s, OutputResources r)
      : s_(s), res_(std::move(r)), packer_(cc::Layout{s.config.can.base_id, s.config.can.extended_ids}) {
    for (const auto& sink : res_.sinks) was_up_.push_back(sink->up());
    res_.gpio->set_fault(true);
  }

  void run() override {
    std::int64_t next_service = 0;
    while (!s_.stop.load(std::memory_order_relaxed)) {
      s_.output_beat.beat();
      const std::int64_t now = mono_ns();
      if (now >= next_service) {
        service(now);
        next_service = now + kServiceNs;
      }
      const std::uint32_t ticket = s_.results_bell.ticket();
      if (const ScanReport* r = s_.results.front()) {
        publish(*r);
        s_.results.pop();
        continue;
      }
      if (s_.odometry_done.load(std::memory_order_acquire) && s_.results.front() == nullptr &&
          !s_.output_done.load(std::memory_order_relaxed)) {
        // File source: odometry handled the last scan and every result is published.
        for (auto& sink : res_.sinks) sink->flush();
        s_.output_done.store(true, std::memory_order_release);
      }
      if (now - last_set_ns_ >= 2 * kCycleNs && now - last_status_ns_ >= kCycleNs) status_only(now);
      update_fault(now);
      // Sleep until the next thing due (sink service, a status-only set, the fault output
      // going stale), a result, or the heartbeat's idle wait, whichever comes first.
      const std::int64_t status_due = std::max(last_set_ns_ + 2 * kCycleNs, last_status_ns_ + kCycleNs);
      const std::int64_t due = std::min({next_service, status_due, now + idle_wait_ns(s_.config)});
      s_.results_bell.wait(ticket, std::max<std::int64_t>(due - now, 1'000'000));
    }
    for (auto& sink : res_.sinks) sink->flush();
    res_.gpio->set_fault(true);
  }

 private:
  void publish(const ScanReport& r) {
    cc::OdometrySet set;
    set.stamp_ns = r.stamp_ns;
    set.x_m = r.pose.x;
    set.y_m = r.pose.y;
    set.yaw_rad = r.pose.yaw;
    // A scan no registration measured has NaN variances: "not available" on the wire, not zero.
    set.std_x_m = cfear::sigma_of(r.var_x);
    set.std_y_m = cfear::sigma_of(r.var_y);
    set.std_yaw_rad = cfear::sigma_of(r.var_yaw);
    set.vx_mps = r.velocity.vx;
    set.vy_mps = r.velocity.vy;
    set.yaw_rate_radps = r.velocity.yaw_rate;
    set.correspondences = r.correspondences;
    set.min_eigenvalue = r.min_eigenvalue;
    set.state = state_of(r.status);
    set.processing_time_s = static_cast<double>(r.processing_ns) * 1e-9;
    const std::int64_t wall = wall_ns();
    set.latency_s = static_cast<double>(wall - r.stamp_ns) * 1e-9;
    send(set, wall);
    const std::int64_t done = mono_ns();
    latency_.add(done - r.last_recv_ns);
    s_.counters.latency_p50_ns.store(latency_.percentile(0.5), std::memory_order_relaxed);
    s_.counters.latency_p99_ns.store(latency_.percentile(0.99), std::memory_order_relaxed);
    s_.counters.latency_max_ns.store(latency_.max(), std::memory_order_relaxed);
    bump(s_.counters.sets_published);
    if (res_.pose_file && !res_.pose_file->write(r.stamp_ns, r.pose)) pose_file_error(done, errno);
    heartbeat_ = !heartbeat_;
    res_.gpio->set_heartbeat(heartbeat_);
    last_state_ = set.state;
    last_set_ns_ = done;
    update_fault(done);
  }

  // The pose file is for test benches: a full disk must not stop the CAN output. Counted, and
  // logged at most once per log.repeat_interval_ms.
  void pose_file_error(std::int64_t now, int err) {
    bump(s_.counters.pose_file_errors);
    std::uint64_t suppressed = 0;
    if (limiter_.allow(kPoseFileKey, now, suppressed))
      spdlog::warn("pose file: cannot write: {}{}", std::strerror(err),
                   suppressed ? fmt::format(" ({} similar suppressed)", suppressed) : std::string());
  }

  void status_only(std::int64_t now) {
    cc::OdometrySet set;  // every value "not available"
    const RadarState radar = s_.counters.radar_state.load();
    // Streaming but no scan for two cycles after scans flowed: the radar went quiet (lost).
    const bool never_published = s_.counters.sets_published.load() == 0;
    set.state = radar == RadarState::Fault ? cc::State::Fault
                : radar == RadarState::Streaming && never_published ? cc::State::Initialising
                                                                    : cc::State::RadarLost;
    send(set, wall_ns());
    bump(s_.counters.status_sets);
    last_state_ = set.state;
    last_status_ns_ = now;
  }

  // The radar's latest Health, into the CFEAR_RadarHealth / CFEAR_RadarRates fields of `set`.
  void add_radar_health(cc::OdometrySet& set, std::int64_t now) {
    radar_health_ = s_.radar_health.read(now, health_timeout_ns_);
    const RadarHealthSnapshot& h = radar_health_;
    if (!h.known) return;  // every field "not available", RadarHealth UNKNOWN
    set.radar_health = h.status;
    set.radar_transmitting = h.transmitting;
    set.radar_worst_field = h.worst_field;
    if (h.encoder_errors)
      set.radar_encoder_errors = static_cast<std::uint32_t>(std::max<std::int32_t>(*h.encoder_errors, 0));
    set.radar_hottest_c = static_cast<double>(h.hottest_c);
    set.radar_rotation_hz = static_cast<double>(h.rotation_hz);
    set.radar_expected_rotation_hz = static_cast<double>(h.expected_rotation_hz);
    set.radar_packet_rate = static_cast<double>(h.packet_rate);
    set.radar_expected_packet_rate = static_cast<double>(h.expected_packet_rate);
  }

  void send(cc::OdometrySet& set, std::int64_t wall) {
    add_radar_health(set, mono_ns());
    set.sequence = sequence_++;  // one sequence over every set, so consumers can group frames
    set.dropped_scans = static_cast<std::uint16_t>(s_.counters.dropped() & 0xFFFFU);
    set.over_budget_scans = static_cast<std::uint16_t>(s_.counters.dropped_over_budget.load() & 0xFFFFU);
    const cc::FrameSet frames = packer_.pack(set);
    for (auto& sink : res_.sinks) {
      for (const cc::Frame& f : frames) {
        switch (sink->write(f, wall)) {
          case cc::WriteResult::Ok: bump(s_.counters.can_frames_written); break;
          case cc::WriteResult::QueueFull:
          case cc::WriteResult::Down: bump(s_.counters.can_frames_dropped); break;
          case cc::WriteResult::Error: bump(s_.counters.can_errors); break;
        }
      }
      sink->flush();
    }
  }

  void update_fault(std::int64_t now) {
    const bool fresh = now - last_set_ns_ < 2 * kCycleNs;
    const bool good = last_state_ == cc::State::Ok || last_state_ == cc::State::Degraded;
    // gpio.fault_on_radar_unhealthy: the radar's own verdict counts too (unknown never does).
    const bool radar_bad = s_.config.gpio.fault_on_radar_unhealthy && radar_health_.unhealthy();
    res_.gpio->set_fault(!(fresh && good) || radar_bad);
  }

  // Error frames, re-opening, and reporting sink state changes (a normal thread: logs directly).
  void service(std::int64_t now) {
    for (std::size_t i = 0; i < res_.sinks.size(); ++i) {
      auto& sink = *res_.sinks[i];
      sink.service(now);
      const bool up = sink.up();
      if (up != was_up_[i]) {
        if (up) spdlog::info("CAN sink {}: up again", sink.name());
        else spdlog::error("CAN sink {}: down: {}", sink.name(), sink.last_error());
        was_up_[i] = up;
      }
      const cc::SinkStats& st = sink.stats();
      const std::uint64_t problems = st.dropped_full + st.dropped_down + st.errors;
      if (problems != reported_problems_[i % reported_problems_.size()]) {
        reported_problems_[i % reported_problems_.size()] = problems;
        std::uint64_t suppressed = 0;
        if (limiter_.allow(i, now, suppressed))
          spdlog::warn("CAN sink {}: {} frames dropped (queue full {}, down {}), {} errors, {} bus-off{}", sink.name(),
                       st.dropped_full + st.dropped_down, st.dropped_full, st.dropped_down, st.errors, st.bus_off,
                       suppressed ? fmt::format(" ({} similar suppressed)", suppressed) : std::string());
      }
    }
  }

  Shared& s_;
  OutputResources res_;
  cc::Packer packer_;
  LatencyHistogram latency_;
  std::vector<bool> was_up_;
  std::array<std::uint64_t, 16> reported_problems_{};
  RateLimiter limiter_{static_cast<std::int64_t>(s_.config.log.repeat_interval_ms) * 1'000'000};
  bool heartbeat_ = false;
  cc::State last_state_ = cc::State::NotAvailable;
  RadarHealthSnapshot radar_health_;  // as last published
  const std::int64_t health_timeout_ns_ = static_cast<std::int64_t>(s_.config.radar.health_timeout_ms) * 1'000'000;
  std::int64_t last_set_ns_ = -(1LL << 62);
  std::int64_t last_status_ns_ = -(1LL << 62);
  std::uint32_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<Worker> make_output_worker(Shared& shared, OutputResources resources) {
  return std::make_unique<OutputWorker>(shared, std::move(resources));
}

}  // namespace cfear::daemon
