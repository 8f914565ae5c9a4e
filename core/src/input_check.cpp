#include "cfear/input_check.hpp"

#include <cmath>

namespace cfear {

InputError check_scan(const PolarScanView& scan, const Capacity& capacity) noexcept {
  if (scan.azimuth_count == 0 || scan.bin_count == 0) return InputError::EmptyScan;
  if (scan.azimuth_count > capacity.max_azimuths || scan.bin_count > capacity.max_bins) {
    return InputError::OverCapacity;
  }
  const bool bins_present = scan.depth == BinDepth::U8 ? scan.bins8 != nullptr : scan.bins16 != nullptr;
  if (!bins_present || scan.azimuth_rad == nullptr || scan.stamp_ns == nullptr) return InputError::NullData;
  if (scan.row_stride < scan.bin_count) return InputError::BadStride;
  if (!std::isfinite(scan.range_resolution_m) || !(scan.range_resolution_m > 0.0) ||
      !std::isfinite(scan.range_offset_m)) {
    return InputError::BadResolution;
  }
  for (std::uint32_t i = 0; i < scan.azimuth_count; ++i) {
    if (!std::isfinite(scan.azimuth_rad[i])) return InputError::BadAngle;
    if (i > 0 && scan.stamp_ns[i] < scan.stamp_ns[i - 1]) return InputError::NonMonotonicTime;
  }
  return InputError::None;
}

}  // namespace cfear
