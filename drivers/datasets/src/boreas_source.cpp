// Boreas: Oxford's PNG layout, files named by µs stamp, resolution changed on 2021-09-21.
#include "cfear/datasets/navtech_png.hpp"
#include "cfear/datasets/sources.hpp"

namespace cfear::datasets {

std::unique_ptr<RadarSource> open_boreas(const std::filesystem::path& dir, const BoreasOptions& options) {
  std::error_code ec;
  const auto png_dir = std::filesystem::is_directory(dir / "radar", ec) ? dir / "radar" : dir;
  std::vector<NavtechPngSource::Frame> frames;
  for (auto& named : list_numbered_files(png_dir, ".png"))
    frames.push_back({named.number * 1000, std::move(named.file)});

  SensorInfo sensor;
  sensor.model = "CIR204-H";
  sensor.bins = options.bins;
  sensor.range_resolution_m = options.range_resolution_m.value_or(0.0596);
  sensor.range_offset_m = options.range_offset_m;
  sensor.clockwise = options.clockwise;
  ResolutionSwitch change;
  if (!options.range_resolution_m) change = {kBoreasResolutionSwitchNs, 0.04381};
  return std::make_unique<NavtechPngSource>(std::move(frames), sensor, change);
}

}  // namespace cfear::datasets
