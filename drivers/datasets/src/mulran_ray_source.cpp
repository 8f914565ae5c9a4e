// MulRan's raw "ray" CSV: one azimuth per line "ns, angle_deg, encoder_tick, sweep_counter,
// bin_0 … bin_N-1". A scan is the run of lines until the encoder tick wraps.
#include <algorithm>
#include <charconv>
#include <string>

#include "cfear/datasets/sources.hpp"
#include "cfear/datasets/stamps.hpp"
#include "cfear/scan.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {
namespace {

constexpr std::uint32_t kEncoderSize = 5600;

struct Ray {
  std::int64_t stamp_ns = 0;
  std::uint16_t tick = 0;
};

// All rays of one file, bins stored contiguously.
struct RayFile {
  std::vector<Ray> rays;
  std::vector<std::uint8_t> bins;
  std::vector<std::size_t> scan_starts;  // index of the first ray of every scan
};

class MulranRaySource final : public RadarSource {
 public:
  MulranRaySource(std::vector<std::filesystem::path> files, const MulranRayOptions& options)
      : files_(std::move(files)), options_(options) {
    sensor_.model = "CIR204";
    sensor_.bins = options.bins;
    sensor_.encoder_size = kEncoderSize;
    sensor_.range_resolution_m = options.range_resolution_m;
    sensor_.range_offset_m = options.range_offset_m;
    sensor_.clockwise = options.clockwise;
    load(files_.front());  // fail early, and learn the bin count
    file_index_ = 1;
  }

  const SensorInfo& sensor() const noexcept override { return sensor_; }
  std::size_t size_hint() const noexcept override { return files_.size() == 1 ? current_.scan_starts.size() : 0; }

  bool next(OwnedScan& out) override {
    while (scan_index_ >= current_.scan_starts.size()) {
      if (file_index_ >= files_.size()) return false;
      load(files_[file_index_++]);
    }
    const std::size_t first = current_.scan_starts[scan_index_];
    const std::size_t end = scan_index_ + 1 < current_.scan_starts.size()
                                ? current_.scan_starts[scan_index_ + 1]
                                : current_.rays.size();
    ++scan_index_;
    const auto azimuths = static_cast<std::uint32_t>(end - first);
    const std::uint32_t bins = sensor_.bins;
    out.azimuths = azimuths;
    out.bins = bins;
    out.bins8.assign(current_.bins.begin() + static_cast<std::ptrdiff_t>(first * bins),
                     current_.bins.begin() + static_cast<std::ptrdiff_t>(end * bins));
    out.encoder_ticks.resize(azimuths);
    out.azimuth_rad.resize(azimuths);
    out.stamp_ns.resize(azimuths);
    out.valid.assign(azimuths, 1);
    for (std::uint32_t a = 0; a < azimuths; ++a) {
      const Ray& ray = current_.rays[first + a];
      out.encoder_ticks[a] = ray.tick;
      out.azimuth_rad[a] = encoder_to_radians(ray.tick, kEncoderSize);
      out.stamp_ns[a] = ray.stamp_ns;
    }
    out.scan_stamp_ns = out.stamp_ns.back();  // MulRan names a scan by its last azimuth
    out.range_resolution_m = options_.range_resolution_m;
    out.range_offset_m = options_.range_offset_m;
    return true;
  }

 private:
  void load(const std::filesystem::path& file) {
    current_.rays.clear();
    current_.bins.clear();
    current_.scan_starts.clear();
    scan_index_ = 0;
    for_each_line(file, [&](std::string_view line, std::size_t number) {
      if (line.empty()) return;
      parse_line(line, file.string() + ":" + std::to_string(number));
    });
    if (current_.rays.empty()) throw SourceError(file.string() + ": no rays");
  }

  void parse_line(std::string_view line, const std::string& where) {
    const auto fields = split_tokens(line, ",");
    if (fields.size() < 5)
      throw SourceError(where + ": expected 'ns,angle_deg,encoder_tick,sweep_counter,bins…', got " +
                        std::to_string(fields.size()) + " fields");
    const auto bins = static_cast<std::uint32_t>(fields.size() - 4);
    if (sensor_.bins == 0) sensor_.bins = bins;
    if (bins != sensor_.bins)
      throw SourceError(where + ": " + std::to_string(bins) + " bins, expected " +
                        std::to_string(sensor_.bins));
    const auto stamp = parse_integer(fields[0]);
    if (!stamp) throw SourceError(where + ": not an integer ns timestamp: '" + std::string(fields[0]) + "'");
    parse_double(fields[1], where + " (angle)");
    const auto tick = parse_integer(fields[2]);
    if (!tick || *tick < 0 || *tick >= kEncoderSize)
      throw SourceError(where + ": encoder tick '" + std::string(fields[2]) + "' not in 0..5599");
    if (!current_.rays.empty() && *stamp <= current_.rays.back().stamp_ns)
      throw SourceError(where + ": timestamp " + std::to_string(*stamp) +
                        " is not after the previous line's");
    if (current_.rays.empty() || *tick <= current_.rays.back().tick)
      current_.scan_starts.push_back(current_.rays.size());
    current_.rays.push_back({*stamp, static_cast<std::uint16_t>(*tick)});
    for (std::size_t i = 4; i < fields.size(); ++i) {
      unsigned value = 0;
      const auto token = fields[i];
      const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (ec != std::errc() || ptr != token.data() + token.size() || value > 255)
        throw SourceError(where + ": bin " + std::to_string(i - 4) + " is not 0..255: '" +
                          std::string(token) + "'");
      current_.bins.push_back(static_cast<std::uint8_t>(value));
    }
  }

  std::vector<std::filesystem::path> files_;
  MulranRayOptions options_;
  SensorInfo sensor_;
  RayFile current_;
  std::size_t file_index_ = 0;
  std::size_t scan_index_ = 0;
};

}  // namespace

std::unique_ptr<RadarSource> open_mulran_ray(const std::filesystem::path& path, const MulranRayOptions& options) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_regular_file(path, ec)) {
    files.push_back(path);
  } else if (std::filesystem::is_directory(path, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(path, ec))
      if (entry.is_regular_file() && entry.path().extension() == ".csv") files.push_back(entry.path());
    if (files.empty()) throw SourceError(path.string() + ": no .csv files");
    std::sort(files.begin(), files.end());
  } else {
    throw SourceError(path.string() + ": no such file or folder");
  }
  return std::make_unique<MulranRaySource>(std::move(files), options);
}

}  // namespace cfear::datasets
