#pragma once
// The signal table behind signal_specs(): one line per DBC signal.
#include <iterator>
#include <string_view>

#include "cfear/can/messages.hpp"

namespace cfear::can {
namespace detail {
using M = MessageId;

// E2E signals of one message: CRC byte 0, alive counter bits 8-11, sequence bits 12-15.
#define CFEAR_E2E(msg)                                       \
  SignalSpec{"CRC", msg, 0, 8, false, 1.0, 0.0, "", false},  \
  SignalSpec{"AliveCounter", msg, 8, 4, false, 1.0, 0.0, "", false}, \
  SignalSpec{"Sequence", msg, 12, 4, false, 1.0, 0.0, "", false}

inline constexpr SignalSpec kSignals[] = {
    CFEAR_E2E(M::Time),
    {"Stamp", M::Time, 16, 48, false, 0.0001, 0.0, "s", true},
    CFEAR_E2E(M::PositionX),
    {"PoseX", M::PositionX, 16, 32, true, 0.001, 0.0, "m", true},
    {"StdX", M::PositionX, 48, 16, false, 0.001, 0.0, "m", true},
    CFEAR_E2E(M::PositionY),
    {"PoseY", M::PositionY, 16, 32, true, 0.001, 0.0, "m", true},
    {"StdY", M::PositionY, 48, 16, false, 0.001, 0.0, "m", true},
    CFEAR_E2E(M::Heading),
    {"Yaw", M::Heading, 16, 16, true, 0.01, 0.0, "deg", true},
    {"StdYaw", M::Heading, 32, 16, false, 0.001, 0.0, "deg", true},
    {"YawRate", M::Heading, 48, 16, true, 0.01, 0.0, "deg/s", true},
    CFEAR_E2E(M::Velocity),
    {"Vx", M::Velocity, 16, 24, true, 0.001, 0.0, "m/s", true},
    {"Vy", M::Velocity, 40, 24, true, 0.001, 0.0, "m/s", true},
    CFEAR_E2E(M::Quality),
    {"Correspondences", M::Quality, 16, 16, false, 1.0, 0.0, "", true},
    {"MinEigenvalue", M::Quality, 32, 32, false, 0.001, 0.0, "", true},
    CFEAR_E2E(M::Status),
    {"State", M::Status, 16, 4, false, 1.0, 0.0, "", false},
    {"DroppedScans", M::Status, 24, 16, false, 1.0, 0.0, "", false},
    {"OverBudgetScans", M::Status, 40, 16, false, 1.0, 0.0, "", false},
    CFEAR_E2E(M::Timing),
    {"ProcessingTime", M::Timing, 16, 16, false, 0.01, 0.0, "ms", true},
    {"Latency", M::Timing, 32, 16, false, 0.1, 0.0, "ms", true},
    CFEAR_E2E(M::RadarHealth),
    {"RadarHealth", M::RadarHealth, 16, 4, false, 1.0, 0.0, "", false},
    {"Transmitting", M::RadarHealth, 20, 2, false, 1.0, 0.0, "", true},
    {"WorstField", M::RadarHealth, 24, 4, false, 1.0, 0.0, "", true},
    {"EncoderErrors", M::RadarHealth, 32, 16, false, 1.0, 0.0, "", true},
    {"HottestTemp", M::RadarHealth, 48, 16, true, 0.1, 0.0, "degC", true},
    CFEAR_E2E(M::RadarRates),
    {"Rotation", M::RadarRates, 16, 12, false, 0.01, 0.0, "Hz", true},
    {"ExpectedRotation", M::RadarRates, 28, 12, false, 0.01, 0.0, "Hz", true},
    {"PacketRate", M::RadarRates, 40, 12, false, 2.0, 0.0, "1/s", true},
    {"ExpectedPacketRate", M::RadarRates, 52, 12, false, 2.0, 0.0, "1/s", true},
};
#undef CFEAR_E2E

// Index of a signal in kSignals; used at compile time so a typo fails the build.
consteval std::size_t signal_index(MessageId message, std::string_view name) {
  for (std::size_t i = 0; i < std::size(kSignals); ++i) {
    if (kSignals[i].message == message && name == kSignals[i].name) return i;
  }
  throw "no such signal";
}
}  // namespace detail

}  // namespace cfear::can
