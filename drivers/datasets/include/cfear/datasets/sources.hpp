#pragma once
// Opening a recorded radar sequence. Every factory returns a RadarSource that yields the scans
// in time order and throws SourceError (naming the file) for malformed input. Option fields
// start at the dataset's own values; command-line overrides simply assign them.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::datasets {

// Oxford Radar RobotCar (CTS350-X). `dir` is the sequence folder (radar.timestamps + radar/)
// or the radar/ folder itself (radar.timestamps beside it or inside it).
// A folder written by `cfear sim` also holds sequence.txt ("key value" lines); its sensor,
// clockwise, range_resolution_m and bins replace the Oxford defaults. Options set here win over both.
struct OxfordOptions {
  std::uint32_t bins = 0;                    // expected bins per azimuth; 0 = from the first PNG
  std::optional<double> range_resolution_m;  // default 0.0438
  std::optional<double> range_offset_m;      // default 0
  std::optional<bool> clockwise;             // default true: Oxford's sensor is mounted upside down
  bool skip_invalid = true;                  // drop scans flagged 0 in radar.timestamps
};
std::unique_ptr<RadarSource> open_oxford(const std::filesystem::path& dir, const OxfordOptions& options = {});

// Boreas (CIR204-H): same PNG layout, files <µs>.png in `dir` or dir/radar. 3360 bins;
// 0.0596 m/bin before UNIX 1632182400 s, 0.04381 m from then on; range offset -0.31 m.
struct BoreasOptions {
  std::uint32_t bins = 3360;
  std::optional<double> range_resolution_m;  // set: no switch by date
  double range_offset_m = -0.31;
  bool clockwise = false;
};
inline constexpr std::int64_t kBoreasResolutionSwitchNs = 1632182400LL * 1'000'000'000LL;
std::unique_ptr<RadarSource> open_boreas(const std::filesystem::path& dir, const BoreasOptions& options = {});

// A folder of polar PNGs without metadata, one scan per file, azimuths spaced uniformly.
struct PolarPngOptions {
  bool rows_are_azimuths = true;        // false: rows are range bins (MulRan, RADIATE)
  std::uint32_t bins = 0;               // expected bins per azimuth; 0 = from the image
  std::uint32_t azimuths = 0;           // expected azimuths; 0 = from the image
  double range_resolution_m = 0.0438;
  double range_offset_m = 0.0;
  double rotation_hz = 4.0;             // spreads the azimuth stamps over one rotation
  std::uint32_t encoder_size = 5600;
  bool stamp_is_last_azimuth = false;   // the file's stamp is the last (true) or first azimuth's
  bool clockwise = false;
  std::filesystem::path timestamps;     // one stamp per file in name order; empty: from the names
  std::string model = "polar-png";
};
std::unique_ptr<RadarSource> open_polar_png(const std::filesystem::path& dir, const PolarPngOptions& options);

// MulRan polar PNGs (sensor_data/radar/polar/<ns>.png): rows = 3360 range bins of 0.0595238 m,
// columns = 400 azimuths. The name is the ns stamp of the last azimuth (as in MulRan's ray files).
PolarPngOptions mulran_polar_options();
std::unique_ptr<RadarSource> open_mulran_polar(const std::filesystem::path& dir);

// MulRan ray CSV: one line per azimuth "ns, angle_deg, encoder_tick, sweep_counter, bins…".
// `path` is one .csv file or a folder of them (name order); a scan ends where the ticks wrap.
struct MulranRayOptions {
  std::uint32_t bins = 3360;            // 0 = from the first line
  double range_resolution_m = 0.0595238;
  double range_offset_m = 0.0;
  bool clockwise = false;
};
std::unique_ptr<RadarSource> open_mulran_ray(const std::filesystem::path& path, const MulranRayOptions& options = {});

// PNG files in `dir` sorted by the number in their name; throws SourceError if `dir` is missing,
// holds no PNG, or a name is not an integer.
struct NamedFile {
  std::int64_t number = 0;
  std::filesystem::path file;
};
std::vector<NamedFile> list_numbered_files(const std::filesystem::path& dir, const std::string& extension);

}  // namespace cfear::datasets
