#include "cfear/datasets/navtech_png.hpp"

#include <cmath>
#include <string>

#include "cfear/scan.hpp"

namespace cfear::datasets {
namespace {

std::int64_t read_le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8U) | p[i];
  return static_cast<std::int64_t>(v);
}

void resize_scan(OwnedScan& out, std::uint32_t azimuths, std::uint32_t bins) {
  out.azimuths = azimuths;
  out.bins = bins;
  out.bins8.resize(static_cast<std::size_t>(azimuths) * bins);
  out.encoder_ticks.resize(azimuths);
  out.azimuth_rad.resize(azimuths);
  out.stamp_ns.resize(azimuths);
  out.valid.resize(azimuths);
}

}  // namespace

void decode_navtech_png(const GrayImage& image, const std::filesystem::path& file,
                        std::uint32_t expected_bins, std::uint32_t encoder_size, OwnedScan& out) {
  const std::string name = file.string();
  if (image.width <= kNavtechMetadataColumns)
    throw SourceError(name + ": width " + std::to_string(image.width) +
                      " leaves no FFT bins after the 11 metadata columns");
  const std::uint32_t bins = image.width - kNavtechMetadataColumns;
  if (expected_bins != 0 && bins != expected_bins)
    throw SourceError(name + ": wrong width " + std::to_string(image.width) + " (expected " +
                      std::to_string(expected_bins + kNavtechMetadataColumns) + " = 11 metadata + " +
                      std::to_string(expected_bins) + " bins)");
  if (image.height == 0) throw SourceError(name + ": no azimuth rows");
  resize_scan(out, image.height, bins);
  for (std::uint32_t row = 0; row < image.height; ++row) {
    const std::uint8_t* p = image.pixels.data() + static_cast<std::size_t>(row) * image.width;
    const std::int64_t stamp_us = read_le64(p);
    const auto ticks = static_cast<std::uint16_t>(p[8] | (p[9] << 8U));
    if (encoder_size != 0 && ticks >= encoder_size)
      throw SourceError(name + ": row " + std::to_string(row) + ": encoder tick " +
                        std::to_string(ticks) + " >= encoder size " + std::to_string(encoder_size));
    if (row > 0 && stamp_us * 1000 < out.stamp_ns[row - 1])
      throw SourceError(name + ": row " + std::to_string(row) +
                        ": azimuth timestamp goes backwards (" + std::to_string(stamp_us) +
                        " us after " + std::to_string(out.stamp_ns[row - 1] / 1000) + " us)");
    out.stamp_ns[row] = stamp_us * 1000;
    out.encoder_ticks[row] = ticks;
    out.azimuth_rad[row] = encoder_to_radians(ticks, encoder_size);
    out.valid[row] = p[10] == 255 ? 1 : 0;
    std::copy(p + kNavtechMetadataColumns, p + image.width,
              out.bins8.begin() + static_cast<std::ptrdiff_t>(row) * bins);
  }
}

void write_navtech_png(const std::filesystem::path& file, const OwnedScan& scan) {
  GrayImage image;
  image.width = scan.bins + kNavtechMetadataColumns;
  image.height = scan.azimuths;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height, 0);
  for (std::uint32_t row = 0; row < scan.azimuths; ++row) {
    std::uint8_t* p = image.pixels.data() + static_cast<std::size_t>(row) * image.width;
    const auto stamp_us = static_cast<std::uint64_t>(scan.stamp_ns[row] / 1000);
    for (unsigned i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(stamp_us >> (8U * i));
    p[8] = static_cast<std::uint8_t>(scan.encoder_ticks[row] & 0xFFU);
    p[9] = static_cast<std::uint8_t>(scan.encoder_ticks[row] >> 8U);
    p[10] = scan.valid.empty() || scan.valid[row] != 0 ? 255 : 0;
    const auto* src = scan.bins8.data() + static_cast<std::size_t>(row) * scan.bins;
    std::copy(src, src + scan.bins, p + kNavtechMetadataColumns);
  }
  write_gray_png(file, image);
}

NavtechPngSource::NavtechPngSource(std::vector<Frame> frames, SensorInfo sensor,
                                   ResolutionSwitch change)
    : frames_(std::move(frames)), sensor_(std::move(sensor)), change_(change) {
  if (frames_.empty()) throw SourceError("no radar scans to read");
  const ImageSize size = read_png_size(frames_.front().file);
  if (sensor_.bins == 0) {
    if (size.width <= kNavtechMetadataColumns)
      throw SourceError(frames_.front().file.string() + ": width " + std::to_string(size.width) +
                        " leaves no FFT bins after the 11 metadata columns");
    sensor_.bins = size.width - kNavtechMetadataColumns;
  }
  sensor_.azimuths = size.height;
  base_resolution_m_ = sensor_.range_resolution_m;
  if (change_.switch_ns != 0 && frames_.front().stamp_ns >= change_.switch_ns)
    sensor_.range_resolution_m = change_.resolution_after_m;
}

bool NavtechPngSource::next(OwnedScan& out) {
  if (index_ >= frames_.size()) return false;
  const Frame& frame = frames_[index_++];  // advance first: a bad file can be skipped
  read_gray_png(frame.file, image_);
  decode_navtech_png(image_, frame.file, sensor_.bins, sensor_.encoder_size, out);
  out.scan_stamp_ns = frame.stamp_ns;
  const bool after = change_.switch_ns != 0 && frame.stamp_ns >= change_.switch_ns;
  out.range_resolution_m = after ? change_.resolution_after_m : base_resolution_m_;
  out.range_offset_m = sensor_.range_offset_m;
  return true;
}

}  // namespace cfear::datasets
