#include "cfear/capture/rotation_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace cfear::capture {

using datasets::OwnedScan;

void RotationAssembler::clear(OwnedScan& s) const {
  const std::size_t n = sensor_.azimuths;
  s.azimuths = sensor_.azimuths;
  s.bins = sensor_.bins;
  s.bins8.assign(n * sensor_.bins, 0);
  s.encoder_ticks.assign(n, 0);
  s.azimuth_rad.assign(n, 0.0);
  s.stamp_ns.assign(n, 0);
  s.valid.assign(n, 0);
  s.range_resolution_m = sensor_.range_resolution_m;
  s.range_offset_m = sensor_.range_offset_m;
  s.scan_stamp_ns = 0;
}

void RotationAssembler::configure(const datasets::SensorInfo& sensor) {
  sensor_ = sensor;
  configured_ = sensor.azimuths > 0 && sensor.encoder_size > 0;
  clear(filling_);
  filled_ = 0;
  last_slot_ = -1;
  has_ready_ = false;
}

bool RotationAssembler::add(std::uint16_t ticks, std::int64_t stamp_ns, std::span<const std::uint8_t> bins) {
  if (!configured()) return false;
  ++stats_.packets;
  const std::uint64_t n = sensor_.azimuths;
  const std::uint64_t enc = sensor_.encoder_size;
  const auto slot = static_cast<std::int64_t>(((ticks % enc) * n + enc / 2) / enc % n);
  bool closed = false;
  if (last_slot_ >= 0 && slot < last_slot_ && last_slot_ - slot > static_cast<std::int64_t>(n / 2))
    closed = close_rotation();
  last_slot_ = std::max(last_slot_, slot);
  const auto i = static_cast<std::size_t>(slot);
  if (filling_.valid[i]) {
    ++stats_.duplicates;
    return closed;
  }
  filling_.valid[i] = 1;
  ++filled_;
  filling_.encoder_ticks[i] = static_cast<std::uint16_t>(ticks % enc);
  filling_.azimuth_rad[i] = encoder_to_radians(ticks, sensor_.encoder_size);
  filling_.stamp_ns[i] = stamp_ns;
  const std::size_t count = std::min<std::size_t>(bins.size(), sensor_.bins);
  std::copy_n(bins.begin(), count, filling_.bins8.begin() + static_cast<std::ptrdiff_t>(i * sensor_.bins));
  return closed;
}

bool RotationAssembler::close_rotation() {
  const std::uint32_t n = sensor_.azimuths;
  const std::uint32_t filled = filled_;
  last_slot_ = -1;
  filled_ = 0;
  if (filled == 0) return false;
  if (static_cast<double>(filled) < min_fill_ * static_cast<double>(n)) {
    ++stats_.dropped_incomplete;
    clear(filling_);
    return false;
  }
  // Invalid slots: nominal angle, time interpolated from the nearest valid slot before (or
  // after) at the rotation rate, so motion compensation sees a monotonic sweep.
  const double slot_ns = 1e9 / (sensor_.rotation_hz > 0 ? sensor_.rotation_hz : 4.0) / n;
  std::int64_t first_valid = -1, last_valid = -1;
  for (std::uint32_t i = 0; i < n; ++i)
    if (filling_.valid[i]) {
      if (first_valid < 0) first_valid = i;
      last_valid = i;
    }
  std::int64_t prev = -1;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (filling_.valid[i]) {
      prev = i;
      continue;
    }
    filling_.encoder_ticks[i] =
        static_cast<std::uint16_t>(std::uint64_t{i} * sensor_.encoder_size / n);
    filling_.azimuth_rad[i] = encoder_to_radians(filling_.encoder_ticks[i], sensor_.encoder_size);
    const std::int64_t ref = prev >= 0 ? prev : first_valid;
    const auto steps = static_cast<double>(static_cast<std::int64_t>(i) - ref);
    filling_.stamp_ns[i] = filling_.stamp_ns[static_cast<std::size_t>(ref)] +
                           static_cast<std::int64_t>(std::llround(steps * slot_ns));
    ++stats_.missing_azimuths;
  }
  const std::int64_t t0 = filling_.stamp_ns[static_cast<std::size_t>(first_valid)];
  const std::int64_t t1 = filling_.stamp_ns[static_cast<std::size_t>(last_valid)];
  filling_.scan_stamp_ns = t0 + (t1 - t0) / 2;
  std::swap(filling_, ready_);
  has_ready_ = true;
  ++stats_.scans;
  clear(filling_);
  return true;
}

bool RotationAssembler::finish() { return configured() && close_rotation(); }

void RotationAssembler::take(OwnedScan& out) {
  if (!has_ready_) return;
  std::swap(out, ready_);
  has_ready_ = false;
}

}  // namespace cfear::capture
