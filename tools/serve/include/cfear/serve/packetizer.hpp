#pragma once
// Turns RadarSource scans into Colossus messages, with the firmware_if encoders: the
// configuration message that describes the source's sensor, and one FFT message per valid
// azimuth row (its encoder reading and timestamp as the source gave them).
#include <cstdint>
#include <span>
#include <vector>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::serve {

// The configuration message for `sensor`: the fixed bytes (bin size rounded to the protocol's
// 0.1 mm unit; rotation and packet rate times `speed`, as the data will arrive), then the
// ConfigurationData protobuf with the exact bin size (radar_health.hpp).
std::vector<std::uint8_t> configuration_message(const datasets::SensorInfo& sensor, double speed = 1.0);

class Packetizer {
 public:
  // Encodes row `row` of `scan` into an internal buffer and returns the whole message, valid
  // until the next call. `stamp_ns` is written as the packet's NTP time.
  std::span<const std::uint8_t> fft(const datasets::OwnedScan& scan, std::uint32_t row,
                                    std::uint16_t sweep_counter, std::int64_t stamp_ns);

 private:
  std::vector<std::uint8_t> buffer_;
};

}  // namespace cfear::serve
