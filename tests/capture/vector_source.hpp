#pragma once
// Test helper: a RadarSource over scans built from SynthRadar (so every byte is known).
#include <vector>

#include "cfear/datasets/radar_source.hpp"
#include "colossus_stream.hpp"

namespace cfear::test {

inline datasets::OwnedScan synth_scan(const SynthRadar& r, std::uint32_t rotation) {
  datasets::OwnedScan s;
  s.azimuths = r.azimuths;
  s.bins = r.bins;
  s.range_resolution_m = r.bin_size * 1e-4;
  for (std::uint32_t a = 0; a < r.azimuths; ++a) {
    s.encoder_ticks.push_back(r.ticks(a));
    s.azimuth_rad.push_back(encoder_to_radians(r.ticks(a), r.encoder));
    s.stamp_ns.push_back(r.stamp(rotation, a));
    s.valid.push_back(1);
    for (std::uint32_t b = 0; b < r.bins; ++b) s.bins8.push_back(SynthRadar::bin_value(rotation, a, b));
  }
  return s;
}

class VectorSource final : public datasets::RadarSource {
 public:
  VectorSource(const SynthRadar& radar, std::uint32_t scans) {
    info_.model = "synthetic";
    info_.azimuths = radar.azimuths;
    info_.bins = radar.bins;
    info_.encoder_size = radar.encoder;
    info_.range_resolution_m = radar.bin_size * 1e-4;
    info_.rotation_hz = radar.rotation_hz;
    for (std::uint32_t k = 0; k < scans; ++k) scans_.push_back(synth_scan(radar, k));
  }
  const datasets::SensorInfo& sensor() const noexcept override { return info_; }
  bool next(datasets::OwnedScan& out) override {
    if (next_ >= scans_.size()) return false;
    out = scans_[next_++];
    return true;
  }
  std::size_t size_hint() const noexcept override { return scans_.size(); }

 private:
  datasets::SensorInfo info_;
  std::vector<datasets::OwnedScan> scans_;
  std::size_t next_ = 0;
};

}  // namespace cfear::test
