#include "cfear/can/packer.hpp"

#include <cmath>
#include <numbers>

#include "bits.hpp"
#include "cfear/can/crc8.hpp"
#include "signal_table.hpp"

namespace cfear::can {
namespace {
using detail::kSignals;
using detail::signal_index;
using M = MessageId;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::int64_t kNsPerStampUnit = 100'000;  // Stamp resolution 0.1 ms
// Contract range of Stamp: 0 .. 9e9 s (year 2255), so that nanoseconds fit an int64.
constexpr std::int64_t kMaxStampRaw = 90'000'000'000'000;

double wrap_deg(double deg) noexcept {
  const double w = std::remainder(deg, 360.0);  // [-180, 180]
  return w == -180.0 ? 180.0 : w;
}

// One payload signal: where it lives and how it maps to OdometrySet, in DBC units.
struct Binding {
  std::size_t signal;
  double (*get)(const OdometrySet&);
  void (*set)(OdometrySet&, double);
};

double optional_count(const std::optional<std::uint32_t>& v) noexcept {
  return v ? static_cast<double>(*v) : std::nan("");
}

State state_of(double raw) noexcept {
  const auto v = static_cast<int>(raw);
  return (v >= 0 && v <= static_cast<int>(State::Fault)) ? static_cast<State>(v) : State::NotAvailable;
}

RadarHealth radar_health_of(double raw) noexcept {
  const auto v = static_cast<int>(raw);
  return (v >= 0 && v <= static_cast<int>(RadarHealth::Unknown)) ? static_cast<RadarHealth>(v) : RadarHealth::Unknown;
}
double optional_flag(const std::optional<bool>& v) noexcept { return v ? (*v ? 1.0 : 0.0) : std::nan(""); }
std::optional<bool> flag_of(double v) noexcept {
  if (std::isnan(v)) return std::nullopt;
  return v != 0.0;  // raw 2 is outside the contract: read as "yes", as any non-zero
}

// Stamp is handled in integers (see pack_message/unpack_message): not bound here.
constexpr Binding kBindings[] = {
    {signal_index(M::PositionX, "PoseX"), [](const OdometrySet& s) { return s.x_m; },
     [](OdometrySet& s, double v) { s.x_m = v; }},
    {signal_index(M::PositionX, "StdX"), [](const OdometrySet& s) { return s.std_x_m; },
     [](OdometrySet& s, double v) { s.std_x_m = v; }},
    {signal_index(M::PositionY, "PoseY"), [](const OdometrySet& s) { return s.y_m; },
     [](OdometrySet& s, double v) { s.y_m = v; }},
    {signal_index(M::PositionY, "StdY"), [](const OdometrySet& s) { return s.std_y_m; },
     [](OdometrySet& s, double v) { s.std_y_m = v; }},
    {signal_index(M::Heading, "Yaw"), [](const OdometrySet& s) { return wrap_deg(s.yaw_rad * kRadToDeg); },
     [](OdometrySet& s, double v) { s.yaw_rad = v * kDegToRad; }},
    {signal_index(M::Heading, "StdYaw"), [](const OdometrySet& s) { return s.std_yaw_rad * kRadToDeg; },
     [](OdometrySet& s, double v) { s.std_yaw_rad = v * kDegToRad; }},
    {signal_index(M::Heading, "YawRate"), [](const OdometrySet& s) { return s.yaw_rate_radps * kRadToDeg; },
     [](OdometrySet& s, double v) { s.yaw_rate_radps = v * kDegToRad; }},
    {signal_index(M::Velocity, "Vx"), [](const OdometrySet& s) { return s.vx_mps; },
     [](OdometrySet& s, double v) { s.vx_mps = v; }},
    {signal_index(M::Velocity, "Vy"), [](const OdometrySet& s) { return s.vy_mps; },
     [](OdometrySet& s, double v) { s.vy_mps = v; }},
    {signal_index(M::Quality, "Correspondences"),
     [](const OdometrySet& s) { return optional_count(s.correspondences); },
     [](OdometrySet& s, double v) {
       s.correspondences = std::isnan(v) ? std::nullopt : std::optional<std::uint32_t>(static_cast<std::uint32_t>(v));
     }},
    {signal_index(M::Quality, "MinEigenvalue"), [](const OdometrySet& s) { return s.min_eigenvalue; },
     [](OdometrySet& s, double v) { s.min_eigenvalue = v; }},
    {signal_index(M::Status, "State"), [](const OdometrySet& s) { return static_cast<double>(s.state); },
     [](OdometrySet& s, double v) { s.state = state_of(v); }},
    {signal_index(M::Status, "DroppedScans"),
     [](const OdometrySet& s) { return static_cast<double>(s.dropped_scans); },
     [](OdometrySet& s, double v) { s.dropped_scans = static_cast<std::uint16_t>(v); }},
    {signal_index(M::Status, "OverBudgetScans"),
     [](const OdometrySet& s) { return static_cast<double>(s.over_budget_scans); },
     [](OdometrySet& s, double v) { s.over_budget_scans = static_cast<std::uint16_t>(v); }},
    {signal_index(M::Timing, "ProcessingTime"), [](const OdometrySet& s) { return s.processing_time_s * 1e3; },
     [](OdometrySet& s, double v) { s.processing_time_s = v * 1e-3; }},
    {signal_index(M::Timing, "Latency"), [](const OdometrySet& s) { return s.latency_s * 1e3; },
     [](OdometrySet& s, double v) { s.latency_s = v * 1e-3; }},
    {signal_index(M::RadarHealth, "RadarHealth"),
     [](const OdometrySet& s) { return static_cast<double>(s.radar_health); },
     [](OdometrySet& s, double v) { s.radar_health = radar_health_of(v); }},
    {signal_index(M::RadarHealth, "Transmitting"), [](const OdometrySet& s) { return optional_flag(s.radar_transmitting); },
     [](OdometrySet& s, double v) { s.radar_transmitting = flag_of(v); }},
    {signal_index(M::RadarHealth, "WorstField"),
     [](const OdometrySet& s) { return s.radar_worst_field ? static_cast<double>(*s.radar_worst_field) : std::nan(""); },
     [](OdometrySet& s, double v) {
       s.radar_worst_field = std::isnan(v) || v >= kHealthFieldCount
                                 ? std::nullopt
                                 : std::optional<HealthField>(static_cast<HealthField>(static_cast<int>(v)));
     }},
    {signal_index(M::RadarHealth, "EncoderErrors"),
     [](const OdometrySet& s) { return optional_count(s.radar_encoder_errors); },
     [](OdometrySet& s, double v) {
       s.radar_encoder_errors = std::isnan(v) ? std::nullopt : std::optional<std::uint32_t>(static_cast<std::uint32_t>(v));
     }},
    {signal_index(M::RadarHealth, "HottestTemp"), [](const OdometrySet& s) { return s.radar_hottest_c; },
     [](OdometrySet& s, double v) { s.radar_hottest_c = v; }},
    {signal_index(M::RadarRates, "Rotation"), [](const OdometrySet& s) { return s.radar_rotation_hz; },
     [](OdometrySet& s, double v) { s.radar_rotation_hz = v; }},
    {signal_index(M::RadarRates, "ExpectedRotation"), [](const OdometrySet& s) { return s.radar_expected_rotation_hz; },
     [](OdometrySet& s, double v) { s.radar_expected_rotation_hz = v; }},
    {signal_index(M::RadarRates, "PacketRate"), [](const OdometrySet& s) { return s.radar_packet_rate; },
     [](OdometrySet& s, double v) { s.radar_packet_rate = v; }},
    {signal_index(M::RadarRates, "ExpectedPacketRate"), [](const OdometrySet& s) { return s.radar_expected_packet_rate; },
     [](OdometrySet& s, double v) { s.radar_expected_packet_rate = v; }},
};

constexpr std::size_t kStamp = signal_index(M::Time, "Stamp");
constexpr const SignalSpec& kStampSpec = kSignals[kStamp];

std::uint64_t stamp_raw(const std::optional<std::int64_t>& stamp_ns) noexcept {
  if (!stamp_ns) return not_available_raw(kStampSpec);
  if (*stamp_ns <= 0) return 0;
  const std::int64_t units = *stamp_ns / kNsPerStampUnit +
                             (*stamp_ns % kNsPerStampUnit >= kNsPerStampUnit / 2 ? 1 : 0);
  return static_cast<std::uint64_t>(units < kMaxStampRaw ? units : kMaxStampRaw);
}
}  // namespace

std::uint8_t e2e_crc(MessageId id, const std::array<std::uint8_t, 8>& data) noexcept {
  const std::uint16_t did = data_id(id);
  const std::array<std::uint8_t, 2> id_bytes = {static_cast<std::uint8_t>(did),
                                                static_cast<std::uint8_t>(did >> 8)};
  std::uint8_t reg = crc8_j1850_update(kCrc8Init, id_bytes);
  reg = crc8_j1850_update(reg, std::span<const std::uint8_t>(data).subspan(1));
  return static_cast<std::uint8_t>(reg ^ kCrc8XorOut);
}

Frame pack_message(MessageId id, const OdometrySet& set, std::uint8_t alive_counter,
                   const Layout& layout) noexcept {
  Frame frame;
  frame.id = layout.base_id + static_cast<std::uint32_t>(id);
  frame.extended = layout.extended;
  frame.dlc = 8;
  std::uint64_t word = 0;
  for (const Binding& b : kBindings) {
    const SignalSpec& spec = kSignals[b.signal];
    if (spec.message == id) detail::put_raw(word, spec, detail::to_raw(spec, b.get(set)));
  }
  if (id == MessageId::Time) detail::put_raw(word, kStampSpec, stamp_raw(set.stamp_ns));
  word |= static_cast<std::uint64_t>(alive_counter & 0x0FU) << 8;
  word |= static_cast<std::uint64_t>(set.sequence & 0x0FU) << 12;
  detail::store_word(frame.data, word);
  frame.data[0] = e2e_crc(id, frame.data);
  return frame;
}

void unpack_message(MessageId id, const std::array<std::uint8_t, 8>& data,
                    OdometrySet& into) noexcept {
  const std::uint64_t word = detail::load_word(data);
  for (const Binding& b : kBindings) {
    const SignalSpec& spec = kSignals[b.signal];
    if (spec.message == id) b.set(into, detail::to_physical(spec, detail::get_raw(word, spec)));
  }
  if (id == MessageId::Time) {
    const std::uint64_t raw = detail::get_raw(word, kStampSpec);
    // "Not available", and raws beyond the contract range, decode as no stamp.
    into.stamp_ns = raw > static_cast<std::uint64_t>(kMaxStampRaw)
                        ? std::nullopt
                        : std::optional<std::int64_t>(static_cast<std::int64_t>(raw) * kNsPerStampUnit);
  }
  into.sequence = sequence4(data);
}

std::optional<MessageId> message_of(const Frame& frame, const Layout& layout) noexcept {
  if (frame.extended != layout.extended || frame.id < layout.base_id) return std::nullopt;
  const std::uint32_t index = frame.id - layout.base_id;
  if (index >= kMessageCount) return std::nullopt;
  return static_cast<MessageId>(index);
}

FrameSet Packer::pack(const OdometrySet& set) noexcept {
  FrameSet frames;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    frames[i] = pack_message(static_cast<MessageId>(i), set, counters_[i], layout_);
    counters_[i] = static_cast<std::uint8_t>((counters_[i] + 1) & 0x0FU);
  }
  return frames;
}

}  // namespace cfear::can
