#include "cfear/can/messages.hpp"

#include "signal_table.hpp"

namespace cfear::can {

std::span<const SignalSpec> signal_specs() noexcept { return detail::kSignals; }

std::uint64_t not_available_raw(const SignalSpec& spec) noexcept {
  const std::uint64_t all_ones = spec.length >= 64 ? ~0ULL : (1ULL << spec.length) - 1;
  return spec.is_signed ? all_ones >> 1 : all_ones;
}

const char* message_name(MessageId id) noexcept {
  switch (id) {
    case MessageId::Time: return "CFEAR_Time";
    case MessageId::PositionX: return "CFEAR_PositionX";
    case MessageId::PositionY: return "CFEAR_PositionY";
    case MessageId::Heading: return "CFEAR_Heading";
    case MessageId::Velocity: return "CFEAR_Velocity";
    case MessageId::Quality: return "CFEAR_Quality";
    case MessageId::Status: return "CFEAR_Status";
    case MessageId::Timing: return "CFEAR_Timing";
    case MessageId::RadarHealth: return "CFEAR_RadarHealth";
    case MessageId::RadarRates: return "CFEAR_RadarRates";
  }
  return "CFEAR_Unknown";
}

const char* to_string(State state) noexcept {
  switch (state) {
    case State::Initialising: return "INITIALISING";
    case State::Ok: return "OK";
    case State::Degraded: return "DEGRADED";
    case State::RadarLost: return "RADAR_LOST";
    case State::Fault: return "FAULT";
    case State::NotAvailable: return "NOT_AVAILABLE";
  }
  return "UNKNOWN";
}

const char* to_string(RadarHealth health) noexcept {
  switch (health) {
    case RadarHealth::Unhealthy: return "UNHEALTHY";
    case RadarHealth::Warning: return "WARNING";
    case RadarHealth::Healthy: return "HEALTHY";
    case RadarHealth::Unknown: return "UNKNOWN";
  }
  return "UNKNOWN";
}

const char* to_string(HealthField field) noexcept {
  switch (field) {
    case HealthField::DieTemperature: return "DIE_TEMPERATURE";
    case HealthField::SocTemperature: return "SOC_TEMPERATURE";
    case HealthField::VcoTemperature: return "VCO_TEMPERATURE";
    case HealthField::AmbientTemperature: return "AMBIENT_TEMPERATURE";
    case HealthField::Rotation: return "ROTATION";
    case HealthField::PacketRate: return "PACKET_RATE";
    case HealthField::RfHealthCheck: return "RF_HEALTH_CHECK";
    case HealthField::MotorCurrent: return "MOTOR_CURRENT";
  }
  return "UNKNOWN";
}

}  // namespace cfear::can
