// Radar health hand-over between threads, and its one-line description.
#include "cfear/daemon/radar_health.hpp"

#include <spdlog/fmt/fmt.h>

#include <thread>

namespace cfear::daemon {

namespace cc = cfear::can;
namespace nt = cfear::navtech;

namespace {
constexpr auto kRelaxed = std::memory_order_relaxed;

cc::RadarHealth to_can(nt::HealthStatus s) noexcept {
  switch (s) {
    case nt::HealthStatus::Unhealthy: return cc::RadarHealth::Unhealthy;
    case nt::HealthStatus::Warning: return cc::RadarHealth::Warning;
    case nt::HealthStatus::Healthy: return cc::RadarHealth::Healthy;
    case nt::HealthStatus::Unknown: return cc::RadarHealth::Unknown;
  }
  return cc::RadarHealth::Unknown;
}

// A rate the radar measures more than 5 % away from the one it expects.
bool off(float value, float expected) {
  return std::isfinite(value) && std::isfinite(expected) && expected > 0 &&
         std::abs(value - expected) > 0.05F * expected;
}
}  // namespace

void RadarHealthBoard::publish(const nt::HealthSummary& s, std::int64_t now_ns) noexcept {
  seq_.fetch_add(1, std::memory_order_acq_rel);  // odd: readers retry
  std::atomic_thread_fence(std::memory_order_release);
  status_.store(static_cast<std::uint8_t>(to_can(s.worst)), kRelaxed);
  worst_.store(s.worst_index >= 0 && s.worst_index < cc::kHealthFieldCount ? static_cast<std::uint8_t>(s.worst_index)
                                                                             : std::uint8_t{0xFF},
               kRelaxed);
  transmitting_.store(s.transmitting ? (*s.transmitting ? 1 : 0) : 2, kRelaxed);
  rotation_.store(s.rotation_hz.value_or(RadarHealthSnapshot::kNa), kRelaxed);
  expected_rotation_.store(s.expected_rotation_hz.value_or(RadarHealthSnapshot::kNa), kRelaxed);
  packet_rate_.store(s.packet_rate.value_or(RadarHealthSnapshot::kNa), kRelaxed);
  expected_packet_rate_.store(
      s.expected_packet_rate ? static_cast<float>(*s.expected_packet_rate) : RadarHealthSnapshot::kNa, kRelaxed);
  hottest_.store(s.hottest_c.value_or(RadarHealthSnapshot::kNa), kRelaxed);
  encoder_errors_.store(s.encoder_errors ? *s.encoder_errors : -1, kRelaxed);
  at_ns_.store(now_ns, kRelaxed);
  messages_.fetch_add(1, kRelaxed);
  valid_.store(true, kRelaxed);
  seq_.fetch_add(1, std::memory_order_release);
}

void RadarHealthBoard::forget() noexcept {
  seq_.fetch_add(1, std::memory_order_acq_rel);
  valid_.store(false, kRelaxed);
  seq_.fetch_add(1, std::memory_order_release);
}

RadarHealthSnapshot RadarHealthBoard::read(std::int64_t now_ns, std::int64_t timeout_ns) const noexcept {
  RadarHealthSnapshot h;
  for (;;) {
    const std::uint32_t before = seq_.load(std::memory_order_acquire);
    if (before & 1U) {  // the writer is between its two increments: a few stores
      std::this_thread::yield();
      continue;
    }
    h = RadarHealthSnapshot{};
    h.messages = messages_.load(kRelaxed);
    const bool valid = valid_.load(kRelaxed);
    const std::int64_t at = at_ns_.load(kRelaxed);
    h.known = valid && now_ns - at <= timeout_ns;
    if (h.known) {
      h.status = static_cast<cc::RadarHealth>(status_.load(kRelaxed));
      const std::uint8_t w = worst_.load(kRelaxed);
      if (w < cc::kHealthFieldCount) h.worst_field = static_cast<cc::HealthField>(w);
      const std::uint8_t t = transmitting_.load(kRelaxed);
      if (t < 2) h.transmitting = t == 1;
      h.rotation_hz = rotation_.load(kRelaxed);
      h.expected_rotation_hz = expected_rotation_.load(kRelaxed);
      h.packet_rate = packet_rate_.load(kRelaxed);
      h.expected_packet_rate = expected_packet_rate_.load(kRelaxed);
      h.hottest_c = hottest_.load(kRelaxed);
      const std::int64_t e = encoder_errors_.load(kRelaxed);
      if (e >= 0) h.encoder_errors = static_cast<std::int32_t>(e);
    }
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(kRelaxed) == before) return h;
  }
}

std::string describe(const RadarHealthSnapshot& h) {
  if (!h.known) return h.messages == 0 ? "unknown (no Health received)" : "unknown (Health stale or disconnected)";
  std::string out = cc::to_string(h.status);
  std::string why;
  const auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (h.worst_field && h.status != cc::RadarHealth::Healthy && h.status != cc::RadarHealth::Unknown)
    add(fmt::format("worst {}", cc::to_string(*h.worst_field)));
  if (h.transmitting == false) add("not transmitting");
  if (off(h.rotation_hz, h.expected_rotation_hz))
    add(fmt::format("rotation {:.2f} Hz, expected {:.2f}", h.rotation_hz, h.expected_rotation_hz));
  if (off(h.packet_rate, h.expected_packet_rate))
    add(fmt::format("packet rate {:.0f}/s, expected {:.0f}", h.packet_rate, h.expected_packet_rate));
  if (h.encoder_errors && *h.encoder_errors > 0) add(fmt::format("{} encoder errors", *h.encoder_errors));
  if (std::isfinite(h.hottest_c)) add(fmt::format("hottest {:.1f} C", h.hottest_c));
  return why.empty() ? out : out + " (" + why + ")";
}

}  // namespace cfear::daemon
