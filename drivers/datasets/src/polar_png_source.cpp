// Polar PNGs without metadata columns (MulRan, RADIATE, any tool's export): the geometry comes
// from options, the angles are uniform and the azimuth stamps are spread over one rotation.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "cfear/datasets/png_image.hpp"
#include "cfear/datasets/sources.hpp"
#include "cfear/datasets/stamps.hpp"
#include "cfear/scan.hpp"

namespace cfear::datasets {
namespace {

struct Frame {
  std::int64_t stamp_ns = 0;
  std::filesystem::path file;
};

// PNGs in name order (numerically when every name is a number), stamped from the names or
// from a times file with one line per PNG.
std::vector<Frame> list_frames(const std::filesystem::path& dir, const PolarPngOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw SourceError(dir.string() + ": no such folder");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".png") files.push_back(entry.path());
  if (files.empty()) throw SourceError(dir.string() + ": no .png files");
  const bool numeric = std::all_of(files.begin(), files.end(), [](const auto& f) {
    return parse_integer(f.stem().string()).has_value();
  });
  std::sort(files.begin(), files.end(), [numeric](const auto& a, const auto& b) {
    return numeric ? *parse_integer(a.stem().string()) < *parse_integer(b.stem().string())
                   : a.filename() < b.filename();
  });

  std::vector<std::int64_t> stamps;
  std::string stamp_origin;
  if (!options.timestamps.empty()) {
    stamps = read_times_file(options.timestamps);
    stamp_origin = options.timestamps.string();
    if (stamps.size() != files.size())
      throw SourceError(stamp_origin + ": has " + std::to_string(stamps.size()) + " stamps for " +
                        std::to_string(files.size()) + " PNG files in " + dir.string());
  } else {
    stamp_origin = dir.string() + " (file names)";
    for (const auto& f : files) {
      const auto stamp = parse_stamp_ns(f.stem().string());
      if (!stamp)
        throw SourceError(f.string() + ": file name is not a timestamp; give a timestamps file");
      stamps.push_back(*stamp);
    }
  }
  require_increasing(stamps, stamp_origin);
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < files.size(); ++i) frames.push_back({stamps[i], files[i]});
  return frames;
}

class PolarPngSource final : public RadarSource {
 public:
  PolarPngSource(std::vector<Frame> frames, const PolarPngOptions& options)
      : frames_(std::move(frames)), options_(options) {
    const ImageSize size = read_png_size(frames_.front().file);
    sensor_.model = options.model;
    sensor_.azimuths = options.rows_are_azimuths ? size.height : size.width;
    const std::uint32_t stored_bins = options.rows_are_azimuths ? size.width : size.height;
    sensor_.bins = options.bins != 0 ? options.bins : stored_bins;
    sensor_.encoder_size = options.encoder_size;
    sensor_.range_resolution_m = options.range_resolution_m;
    sensor_.range_offset_m = options.range_offset_m;
    sensor_.rotation_hz = options.rotation_hz;
    sensor_.clockwise = options.clockwise;
  }

  const SensorInfo& sensor() const noexcept override { return sensor_; }
  std::size_t size_hint() const noexcept override { return frames_.size(); }

  bool next(OwnedScan& out) override {
    if (index_ >= frames_.size()) return false;
    const Frame& frame = frames_[index_++];
    read_gray_png(frame.file, image_);
    const bool by_row = options_.rows_are_azimuths;
    const std::uint32_t azimuths = by_row ? image_.height : image_.width;
    const std::uint32_t bins = by_row ? image_.width : image_.height;
    const std::string name = frame.file.string();
    if (options_.bins != 0 && bins != options_.bins)
      throw SourceError(name + ": wrong size: " + std::to_string(bins) + " range bins, expected " +
                        std::to_string(options_.bins) + (by_row ? " (image width)" : " (image height)"));
    if (options_.azimuths != 0 && azimuths != options_.azimuths)
      throw SourceError(name + ": wrong size: " + std::to_string(azimuths) + " azimuths, expected " +
                        std::to_string(options_.azimuths));
    if (azimuths == 0 || bins == 0) throw SourceError(name + ": empty image");
    fill(frame, azimuths, bins, out);
    return true;
  }

 private:
  void fill(const Frame& frame, std::uint32_t azimuths, std::uint32_t bins, OwnedScan& out) const {
    out.azimuths = azimuths;
    out.bins = bins;
    out.bins8.resize(static_cast<std::size_t>(azimuths) * bins);
    out.encoder_ticks.resize(azimuths);
    out.azimuth_rad.resize(azimuths);
    out.stamp_ns.resize(azimuths);
    out.valid.assign(azimuths, 1);
    const double period_ns = 1e9 / options_.rotation_hz;
    for (std::uint32_t a = 0; a < azimuths; ++a) {
      const auto ticks = static_cast<std::uint16_t>(
          (static_cast<std::uint64_t>(a) * options_.encoder_size) / azimuths);
      out.encoder_ticks[a] = ticks;
      out.azimuth_rad[a] = encoder_to_radians(ticks, options_.encoder_size);
      const double steps = options_.stamp_is_last_azimuth ? -static_cast<double>(azimuths - 1 - a)
                                                          : static_cast<double>(a);
      out.stamp_ns[a] = frame.stamp_ns + std::llround(steps * period_ns / azimuths);
      std::uint8_t* row = out.bins8.data() + static_cast<std::size_t>(a) * bins;
      if (options_.rows_are_azimuths) {
        const std::uint8_t* src = image_.pixels.data() + static_cast<std::size_t>(a) * image_.width;
        std::copy(src, src + bins, row);
      } else {
        for (std::uint32_t b = 0; b < bins; ++b) row[b] = image_.at(b, a);
      }
    }
    out.scan_stamp_ns = frame.stamp_ns;
    out.range_resolution_m = options_.range_resolution_m;
    out.range_offset_m = options_.range_offset_m;
  }

  std::vector<Frame> frames_;
  PolarPngOptions options_;
  SensorInfo sensor_;
  std::size_t index_ = 0;
  GrayImage image_;
};

}  // namespace

std::unique_ptr<RadarSource> open_polar_png(const std::filesystem::path& dir, const PolarPngOptions& options) {
  if (!(options.rotation_hz > 0.0) || !std::isfinite(options.rotation_hz))
    throw SourceError("polar PNG: rotation rate must be > 0 Hz");
  if (!(options.range_resolution_m > 0.0) || !std::isfinite(options.range_resolution_m))
    throw SourceError("polar PNG: range resolution must be > 0 m");
  if (options.encoder_size == 0 || options.encoder_size > 65535)
    throw SourceError("polar PNG: encoder size must be 1..65535");
  return std::make_unique<PolarPngSource>(list_frames(dir, options), options);
}

PolarPngOptions mulran_polar_options() {
  PolarPngOptions options;
  options.rows_are_azimuths = false;
  options.bins = 3360;
  options.azimuths = 400;
  options.range_resolution_m = 0.0595238;
  options.stamp_is_last_azimuth = true;
  options.model = "CIR204";
  return options;
}

std::unique_ptr<RadarSource> open_mulran_polar(const std::filesystem::path& dir) {
  std::error_code ec;
  const auto nested = dir / "sensor_data" / "radar" / "polar";
  return open_polar_png(std::filesystem::is_directory(nested, ec) ? nested : dir, mulran_polar_options());
}

}  // namespace cfear::datasets
