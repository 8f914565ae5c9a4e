#pragma once
// Writes scans in the Oxford Radar RobotCar layout: one 8-bit grayscale PNG per scan named
// <timestamp_us>.png, one row per azimuth: cols 0-7 int64 LE µs timestamp, 8-9 u16 LE encoder
// ticks, col 10 valid (255), then the bins. Plus radar.timestamps ("<us> 1" per line).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "cfear/datasets/radar_source.hpp"
#include "cfear/sim/render_scans.hpp"
#include "cfear/sim/sequence.hpp"

namespace cfear::sim {

constexpr std::uint32_t kOxfordMetaColumns = 11;

// The PNG image rows for a scan (azimuths x (11 + bins)).
void oxford_rows(const datasets::OwnedScan& scan, std::vector<std::uint8_t>& image);
// Throws std::runtime_error naming the file on failure.
void write_oxford_png(const std::filesystem::path& file, const datasets::OwnedScan& scan);

// File name stamp of a scan: its reference (mid-sweep) time, floored to µs.
inline std::int64_t scan_file_stamp_us(const datasets::OwnedScan& scan) noexcept {
  return scan.scan_stamp_ns / 1000;
}

// Renders and writes a whole sequence into `dir` as Oxford lays it out: radar/<us>.png, radar.timestamps,
// gt/radar_odometry.csv, gt/poses_kitti.txt, gt/poses_tum.txt and sequence.txt. Scans are rendered
// and written on `jobs` threads; the files are the same for any number. `progress` is called on
// the calling thread (render_scans).
void write_oxford_sequence(const std::shared_ptr<const Sequence>& sequence, const std::filesystem::path& dir,
                           const std::function<void(const WriteProgress&)>& progress = {}, unsigned jobs = 1);

}  // namespace cfear::sim
