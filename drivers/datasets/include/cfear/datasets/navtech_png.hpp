#pragma once
// The Oxford Radar RobotCar PNG layout, shared by Boreas and the simulator's output:
// one row per azimuth; cols 0-7 int64 LE UNIX µs stamp, 8-9 uint16 LE encoder ticks,
// col 10 valid flag (255 = valid), cols 11… the FFT bins.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "cfear/datasets/png_image.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::datasets {

inline constexpr std::uint32_t kNavtechMetadataColumns = 11;

// Decodes `image` (read from `file`, named in errors) into `out`. expected_bins = 0 accepts any
// width > 11. Throws SourceError for a wrong width, an encoder tick >= encoder_size or azimuth
// stamps that go backwards. Fills bins8, ticks, angles (counter-clockwise convention of the
// ticks as stored), stamps and valid flags; leaves resolution/offset/scan_stamp to the caller.
void decode_navtech_png(const GrayImage& image, const std::filesystem::path& file,
                        std::uint32_t expected_bins, std::uint32_t encoder_size, OwnedScan& out);

// The inverse, for the simulator and tests: writes `scan` in the layout above (stamps to µs).
void write_navtech_png(const std::filesystem::path& file, const OwnedScan& scan);

// Boreas changed its range resolution on a date: scans stamped at or after `switch_ns`
// use `resolution_after_m`. switch_ns = 0 means no switch.
struct ResolutionSwitch {
  std::int64_t switch_ns = 0;
  double resolution_after_m = 0.0;
};

// A sequence of Navtech-layout PNG files in time order (Oxford, Boreas, simulator).
class NavtechPngSource : public RadarSource {
 public:
  struct Frame {
    std::int64_t stamp_ns = 0;  // the dataset's stamp for the scan (from its name or index)
    std::filesystem::path file;
  };
  // sensor.bins = 0: taken from the first file's width. Throws SourceError when `frames` is
  // empty or the first file cannot be read.
  NavtechPngSource(std::vector<Frame> frames, SensorInfo sensor, ResolutionSwitch change = {});

  const SensorInfo& sensor() const noexcept override { return sensor_; }
  bool next(OwnedScan& out) override;
  std::size_t size_hint() const noexcept override { return frames_.size(); }

 private:
  std::vector<Frame> frames_;
  SensorInfo sensor_;
  ResolutionSwitch change_;
  double base_resolution_m_ = 0.0;
  std::size_t index_ = 0;
  GrayImage image_;
};

}  // namespace cfear::datasets
