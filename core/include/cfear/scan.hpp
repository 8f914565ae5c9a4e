#pragma once
// A non-owning view of one polar radar scan: the contract between every producer
// (dataset readers, the daemon's scan assembler, the simulator) and the estimator.
//
// Conventions (see docs/conventions.md):
//  - row i is one azimuth; its angle is azimuth_rad[i] in the sensor frame, counter-clockwise
//    positive seen from above, x forward. A sensor that spins the other way (Oxford's, mounted
//    upside down) is handled by Config::sensor.clockwise, not by the producer.
//  - bin j of a row is centred at range  r = range_offset_m + range_resolution_m * (j + 0.5).
//  - stamp_ns[i] is the time that azimuth was measured (UNIX ns).
//  - the scan's reference time, at which its pose is reported, is the midpoint of the first
//    and last azimuth timestamps (mid-sweep).
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <numeric>

namespace cfear {

enum class BinDepth : std::uint8_t { U8, U16 };

struct PolarScanView {
  std::uint32_t azimuth_count = 0;
  std::uint32_t bin_count = 0;          // bins per azimuth
  std::size_t row_stride = 0;           // elements from one row to the next (>= bin_count)
  BinDepth depth = BinDepth::U8;
  const std::uint8_t* bins8 = nullptr;  // row-major, when depth == U8
  const std::uint16_t* bins16 = nullptr;  // row-major, when depth == U16
  const double* azimuth_rad = nullptr;  // azimuth_count angles
  const std::int64_t* stamp_ns = nullptr;  // azimuth_count timestamps
  double range_resolution_m = 0.0438;
  double range_offset_m = 0.0;
};

// Angle of an encoder reading; the Navtech encoder counts `encoder_size` ticks per turn.
constexpr double encoder_to_radians(std::uint32_t ticks, std::uint32_t encoder_size) noexcept {
  return encoder_size == 0 ? 0.0
                           : 2.0 * std::numbers::pi * static_cast<double>(ticks % encoder_size) /
                                 static_cast<double>(encoder_size);
}

// Reference (mid-sweep) time of a scan view; 0 for an empty view.
constexpr std::int64_t reference_time_ns(const PolarScanView& scan) noexcept {
  if (scan.azimuth_count == 0 || scan.stamp_ns == nullptr) return 0;
  // first + (last - first) / 2, without overflow for stamps of opposite sign far apart (a
  // corrupt capture's can be anything; validation comes later).
  return std::midpoint(scan.stamp_ns[0], scan.stamp_ns[scan.azimuth_count - 1]);
}

}  // namespace cfear
