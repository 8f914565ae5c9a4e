#pragma once
// Small radar scans and dataset folders written by the tests themselves (never third-party data).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cfear/datasets/navtech_png.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::test {

// A scan whose bin values encode (azimuth, bin) so a reader's layout can be checked exactly.
inline datasets::OwnedScan patterned_scan(std::uint32_t azimuths, std::uint32_t bins, std::int64_t start_ns,
                                          std::int64_t azimuth_period_ns = 625'000) {
  datasets::OwnedScan scan;
  scan.azimuths = azimuths;
  scan.bins = bins;
  scan.bins8.resize(static_cast<std::size_t>(azimuths) * bins);
  for (std::uint32_t a = 0; a < azimuths; ++a) {
    for (std::uint32_t b = 0; b < bins; ++b)
      scan.bins8[static_cast<std::size_t>(a) * bins + b] = static_cast<std::uint8_t>((a * 7 + b * 3) % 251);
    scan.encoder_ticks.push_back(static_cast<std::uint16_t>(a * 5600 / azimuths));
    scan.azimuth_rad.push_back(2.0 * std::numbers::pi * a / azimuths);
    scan.stamp_ns.push_back(start_ns + a * azimuth_period_ns);
    scan.valid.push_back(1);
  }
  scan.scan_stamp_ns = start_ns;
  return scan;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// An Oxford-layout folder: dir/radar.timestamps and dir/radar/<µs>.png for every scan.
inline void write_oxford_folder(const std::filesystem::path& dir, const std::vector<datasets::OwnedScan>& scans) {
  std::filesystem::create_directories(dir / "radar");
  std::ofstream stamps(dir / "radar.timestamps");
  for (const auto& scan : scans) {
    const std::int64_t us = scan.scan_stamp_ns / 1000;
    datasets::write_navtech_png(dir / "radar" / (std::to_string(us) + ".png"), scan);
    stamps << us << " 1\n";
  }
}

}  // namespace cfear::test
