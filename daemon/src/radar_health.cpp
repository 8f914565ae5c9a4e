// Radar health hand-over between threads, and its one-line description.
#include "cfear/daemon/radar_health.hpp"

#include <spdlog/fmt/fmt.h>

#include <thread>

namespace cfear::daemon {

namespace cc = cfear::can;
namespace nt = cfear::navtech;

namespace {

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

// Every field is stored with release and loaded with acquire instead of relaxed plus fences:
// the same ordering for a sequence lock (a reader that sees any field of a newer message then
// sees the newer sequence number), and ThreadSanitizer models it, which it does not do for fences.
constexpr auto kStore = std::memory_order_release;
constexpr auto kLoad = std::memory_order_acquire;

void RadarHealthBoard::publish(const nt::HealthSummary& s, std::int64_t now_ns) noexcept {
  seq_.fetch_add(1, std::memory_order_acq_rel);  // odd: readers retry
  status_.store(static_cast<std::uint8_t>(to_can(s.worst)), kStore);
  worst_.store(s.worst_index >= 0 && s.worst_index < cc::kHealthFieldCount ? static_cast<std::uint8_t>(s.worst_index)
                                                                             : std::uint8_t{0xFF},
               kStore);
  transmitting_.store(s.transmitting ? (*s.transmitting ? 1 : 0) : 2, kStore);
  rotation_.store(s.rotation_hz.value_or(RadarHealthSnapshot::kNa), kStore);
  expected_rotation_.store(s.expected_rotation_hz.value_or(RadarHealthSnapshot::kNa), kStore);
  packet_rate_.store(s.packet_rate.value_or(RadarHealthSnapshot::kNa), kStore);
  expected_packet_rate_.store(
      s.expected_packet_rate ? static_cast<float>(*s.expected_packet_rate) : RadarHealthSnapshot::kNa, kStore);
  hottest_.store(s.hottest_c.value_or(RadarHealthSnapshot::kNa), kStore);
  encoder_errors_.store(s.encoder_errors ? *s.encoder_errors : -1, kStore);
  at_ns_.store(now_ns, kStore);
  messages_.fetch_add(1, kStore);
  valid_.store(true, kStore);
  seq_.fetch_add(1, std::memory_order_release);
}

void RadarHealthBoard::forget() noexcept {
  seq_.fetch_add(1, std::memory_order_acq_rel);
  valid_.store(false, kStore);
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
    h.messages = messages_.load(kLoad);
    const bool valid = valid_.load(kLoad);
    const std::int64_t at = at_ns_.load(kLoad);
    h.known = valid && now_ns - at <= timeout_ns;
    if (h.known) {
      h.status = static_cast<cc::RadarHealth>(status_.load(kLoad));
      const std::uint8_t w = worst_.load(kLoad);
      if (w < cc::kHealthFieldCount) h.worst_field = static_cast<cc::HealthField>(w);
      const std::uint8_t t = transmitting_.load(kLoad);
      if (t < 2) h.transmitting = t == 1;
      h.rotation_hz = rotation_.load(kLoad);
      h.expected_rotation_hz = expected_rotation_.load(kLoad);
      h.packet_rate = packet_rate_.load(kLoad);
      h.expected_packet_rate = expected_packet_rate_.load(kLoad);
      h.hottest_c = hottest_.load(kLoad);
      const std::int64_t e = encoder_errors_.load(kLoad);
      if (e >= 0) h.encoder_errors = static_cast<std::int32_t>(e);
    }
    if (seq_.load(std::memory_order_acquire) == before) return h;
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
