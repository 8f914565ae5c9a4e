#pragma once
// What `cfear serve` tells a client about itself, as a real Colossus radar would: the
// ConfigurationData protobuf after the configuration's fixed bytes, and the Health message
// (type 40) it sends about once a second after start_health_msgs (23). Both describe the data
// actually served: the exact bin size, 8-bit data, and rotation / packet rate scaled by --speed.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::serve {

// Health fault switches, counted in FFT packets produced since start (1-based). 0 = off.
struct HealthFaults {
  std::uint64_t unhealthy_at = 0;         // from packet N the die temperature reads 95 C, UNHEALTHY
  std::uint64_t not_transmitting_at = 0;  // from packet N `transmitting` is false
  double rotation_hz = 0.0;               // > 0: the rotation health reports this (not the real rate)
};

// What the radar announces (configuration) and expects (health): the source's rotation and
// packet rate times the real-time factor.
struct Announced {
  std::uint16_t rotation_mhz = 0;
  std::uint16_t packet_rate = 0;  // azimuth packets per second
};
Announced announced_rates(const datasets::SensorInfo& sensor, double speed);

// The serialised ConfigurationData for `sensor` (model name, exact range resolution as a float,
// data width 8, range in metres, non-contoured data supported).
std::vector<std::uint8_t> configuration_data(const datasets::SensorInfo& sensor);

struct HealthInputs {
  std::uint64_t packets = 0;            // FFT packets produced so far
  double uptime_s = 0.0;                // since the server started
  std::span<const std::string> peers;   // connected clients, "ip:port"
  std::uint32_t max_clients = 3;
};
// A complete Health message (header + protobuf) for the current state.
std::vector<std::uint8_t> health_message(const datasets::SensorInfo& sensor, double speed, const HealthFaults& faults,
                                         const HealthInputs& in);

}  // namespace cfear::serve
