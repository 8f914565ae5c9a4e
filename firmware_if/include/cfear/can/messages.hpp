#pragma once
// The cfeard CAN message set (the contract published as firmware_if/can/cfear.dbc).
//
// Every message is 8 bytes, little-endian (Intel) signals, sent once per radar scan
// (GenMsgCycleTime 250 ms). Bytes 0-1 of every message carry the E2E protection:
//   byte 0      CRC-8 SAE J1850 over data-id low byte, data-id high byte, bytes 1..7
//   bits 8-11   alive counter, +1 mod 16 per transmission of that message
//   bits 12-15  sequence: low 4 bits of the scan sequence number, equal in all frames of a set
// Raw "not available": all ones for unsigned signals, the largest positive raw for signed ones.
// Values out of range saturate to the nearest representable value that is not "not available".
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

namespace cfear::can {

enum class MessageId : std::uint8_t {
  Time = 0,       // Stamp: validity time of the set
  PositionX = 1,  // PoseX, StdX
  PositionY = 2,  // PoseY, StdY
  Heading = 3,    // Yaw, StdYaw, YawRate
  Velocity = 4,   // Vx, Vy
  Quality = 5,    // Correspondences, MinEigenvalue
  Status = 6,     // State, DroppedScans, OverBudgetScans
  Timing = 7,     // ProcessingTime, Latency
  RadarHealth = 8,  // RadarHealth, Transmitting, WorstField, EncoderErrors, HottestTemp
  RadarRates = 9,   // Rotation, ExpectedRotation, PacketRate, ExpectedPacketRate
};
inline constexpr std::size_t kMessageCount = 10;
inline constexpr std::int64_t kCycleTimeMs = 250;

// Message name as in the DBC ("CFEAR_Time").
const char* message_name(MessageId id) noexcept;
// AUTOSAR E2E data id of a message (independent of the CAN identifier): 0xCF00 + index.
constexpr std::uint16_t data_id(MessageId id) noexcept {
  return static_cast<std::uint16_t>(0xCF00U + static_cast<unsigned>(id));
}

enum class State : std::uint8_t {
  Initialising = 0,  // no reference yet (first scan, after a reset)
  Ok = 1,
  Degraded = 2,      // registered but poorly constrained, or predicted
  RadarLost = 3,     // no radar data: pose is predicted or stale
  Fault = 4,         // internal fault: do not use
  NotAvailable = 15,
};
const char* to_string(State state) noexcept;

// The radar's own health (Navtech Health message, type 40): the worst HealthInfo status.
// Unknown: the radar never sent Health, or not recently (not a fault in itself).
enum class RadarHealth : std::uint8_t { Unhealthy = 0, Warning = 1, Healthy = 2, Unknown = 3 };
const char* to_string(RadarHealth health) noexcept;
// Which HealthInfo is the worst (WorstField signal); same order as the Health message.
enum class HealthField : std::uint8_t {
  DieTemperature = 0, SocTemperature = 1, VcoTemperature = 2, AmbientTemperature = 3,
  Rotation = 4, PacketRate = 5, RfHealthCheck = 6, MotorCurrent = 7,
};
inline constexpr std::uint8_t kHealthFieldCount = 8;
const char* to_string(HealthField field) noexcept;

// One consistent set, as produced per scan. SI units; NaN / nullopt = "not available".
struct OdometrySet {
  static constexpr double kNa = std::numeric_limits<double>::quiet_NaN();

  std::uint32_t sequence = 0;            // scan sequence number (wire keeps the low 4 bits)
  std::optional<std::int64_t> stamp_ns;  // UNIX time the pose is valid at (wire: 0.1 ms, 0 .. 9e9 s)
  double x_m = kNa;                      // pose in the odometry frame (wire: 1 mm)
  double y_m = kNa;
  double yaw_rad = kNa;                  // wrapped to (-pi, pi] (wire: 0.01 deg)
  double std_x_m = kNa;                  // 1-sigma uncertainties (wire: 1 mm, 0.001 deg)
  double std_y_m = kNa;
  double std_yaw_rad = kNa;
  double vx_mps = kNa;                   // body-frame velocity (wire: 1 mm/s)
  double vy_mps = kNa;
  double yaw_rate_radps = kNa;           // (wire: 0.01 deg/s)
  std::optional<std::uint32_t> correspondences;  // (wire: u16, saturating)
  double min_eigenvalue = kNa;           // smallest information eigenvalue (wire: 0.001)
  State state = State::NotAvailable;
  std::uint16_t dropped_scans = 0;       // running counters, wrap at 65536
  std::uint16_t over_budget_scans = 0;
  double processing_time_s = kNa;        // per scan (wire: 0.01 ms)
  double latency_s = kNa;                // radar stamp to CAN transmission (wire: 0.1 ms, 0 .. 9e9 s)
  // The radar's Health (CFEAR_RadarHealth, CFEAR_RadarRates), latest message; sent with every set.
  RadarHealth radar_health = RadarHealth::Unknown;
  std::optional<bool> radar_transmitting;
  std::optional<HealthField> radar_worst_field;
  std::optional<std::uint32_t> radar_encoder_errors;  // (wire: u16, saturating)
  double radar_hottest_c = kNa;               // hottest of the four temperatures (wire: 0.1 C)
  double radar_rotation_hz = kNa;             // measured by the radar (wire: 0.01 Hz)
  double radar_expected_rotation_hz = kNa;
  double radar_packet_rate = kNa;             // azimuth packets per second (wire: 2 /s)
  double radar_expected_packet_rate = kNa;
};

// ---- the signal table (drives the packer; the DBC test checks it against cfear.dbc) --------
struct SignalSpec {
  const char* name;      // as in the DBC
  MessageId message;
  std::uint8_t start_bit;  // Intel (little-endian) start bit
  std::uint8_t length;     // bits
  bool is_signed;
  double scale;
  double offset;
  const char* unit;
  bool has_na;  // the "not available" raw exists (VAL_ "NotAvailable" in the DBC)
};
// Every signal of every message, E2E signals included (CRC, AliveCounter, Sequence per message).
std::span<const SignalSpec> signal_specs() noexcept;
// Raw value meaning "not available" for a signal with has_na.
std::uint64_t not_available_raw(const SignalSpec& spec) noexcept;

}  // namespace cfear::can
