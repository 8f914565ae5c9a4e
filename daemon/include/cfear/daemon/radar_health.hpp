#pragma once
// The radar's latest Health (Navtech message 40), handed from the rx thread to the output
// thread (CAN, GPIO) and the supervisor (STATUS, log). One writer (rx), any number of readers:
// a sequence lock over release/acquire atomics, so readers never block the rx thread and always see
// the fields of one message together. No allocation.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "cfear/can/messages.hpp"
#include "cfear/navtech/health.hpp"

namespace cfear::daemon {

struct RadarHealthSnapshot {
  static constexpr float kNa = std::numeric_limits<float>::quiet_NaN();
  bool known = false;  // a Health message arrived within the timeout (else "health unknown")
  std::uint64_t messages = 0;  // Health messages decoded since start
  cfear::can::RadarHealth status = cfear::can::RadarHealth::Unknown;
  std::optional<cfear::can::HealthField> worst_field;
  std::optional<bool> transmitting;
  float rotation_hz = kNa, expected_rotation_hz = kNa;
  float packet_rate = kNa, expected_packet_rate = kNa;
  float hottest_c = kNa;
  std::optional<std::int32_t> encoder_errors;

  // What the GPIO fault rule and the log treat as unhealthy: an UNHEALTHY field, or the
  // transmitter off. Unknown health is never unhealthy.
  bool unhealthy() const noexcept {
    return known && (status == cfear::can::RadarHealth::Unhealthy || transmitting == false);
  }
};

// "healthy", "UNHEALTHY (rotation 3.20 Hz, expected 4.00; die_temperature)" , "unknown" …
std::string describe(const RadarHealthSnapshot& h);

class RadarHealthBoard {
 public:
  // rx thread: a decoded Health message arrived at `now_ns` (monotonic).
  void publish(const cfear::navtech::HealthSummary& s, std::int64_t now_ns) noexcept;
  // rx thread: the connection ended; health is unknown until the next message.
  void forget() noexcept;
  // Any thread. Health older than `timeout_ns` is reported unknown.
  RadarHealthSnapshot read(std::int64_t now_ns, std::int64_t timeout_ns) const noexcept;

 private:
  std::atomic<std::uint32_t> seq_{0};  // odd while the writer is updating
  std::atomic<bool> valid_{false};
  std::atomic<std::int64_t> at_ns_{0};
  std::atomic<std::uint64_t> messages_{0};
  std::atomic<std::uint8_t> status_{3}, worst_{0xFF}, transmitting_{2};  // 2: not reported
  std::atomic<float> rotation_{RadarHealthSnapshot::kNa}, expected_rotation_{RadarHealthSnapshot::kNa};
  std::atomic<float> packet_rate_{RadarHealthSnapshot::kNa}, expected_packet_rate_{RadarHealthSnapshot::kNa};
  std::atomic<float> hottest_{RadarHealthSnapshot::kNa};
  std::atomic<std::int64_t> encoder_errors_{-1};  // -1: not reported
};

}  // namespace cfear::daemon
