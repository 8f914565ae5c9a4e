#include "cfear/sim/oxford_writer.hpp"

#include <png.h>
#include <zlib.h>  // Z_HUFFMAN_ONLY

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "cfear/sim/ground_truth.hpp"
#include "cfear/sim/render_scans.hpp"

namespace cfear::sim {

void oxford_rows(const datasets::OwnedScan& scan, std::vector<std::uint8_t>& image) {
  const std::size_t width = kOxfordMetaColumns + scan.bins;
  image.resize(width * scan.azimuths);
  for (std::uint32_t i = 0; i < scan.azimuths; ++i) {
    std::uint8_t* row = &image[i * width];
    const std::int64_t us = scan.stamp_ns[i] / 1000;
    const std::uint16_t ticks = scan.encoder_ticks[i];
    for (int b = 0; b < 8; ++b) row[b] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(us) >> (8 * b));
    row[8] = static_cast<std::uint8_t>(ticks & 0xffU);
    row[9] = static_cast<std::uint8_t>(ticks >> 8);
    row[10] = scan.valid.empty() || scan.valid[i] != 0 ? 255 : 0;
    std::memcpy(row + kOxfordMetaColumns, &scan.bins8[static_cast<std::size_t>(i) * scan.bins], scan.bins);
  }
}

namespace {
// libpng reports errors by longjmp: nothing with a destructor may live in this frame.
bool write_gray_png(std::FILE* fp, const std::uint8_t* image, std::uint32_t width, std::uint32_t height,
                    const char** error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng error";
    return false;
  }
  png_init_io(png, fp);
  // Radar bins are mostly noise: string matching buys nothing, Huffman coding alone gives files
  // 16 % smaller than deflate level 1 in 80 % of its time.
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_HUFFMAN_ONLY);
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::uint32_t y = 0; y < height; ++y) png_write_row(png, image + static_cast<std::size_t>(y) * width);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}
}  // namespace

void write_oxford_png(const std::filesystem::path& file, const datasets::OwnedScan& scan) {
  std::vector<std::uint8_t> image;
  oxford_rows(scan, image);
  std::FILE* fp = std::fopen(file.c_str(), "wb");
  if (fp == nullptr) throw std::runtime_error("cannot write " + file.string());
  const char* error = "out of memory";
  const bool ok = write_gray_png(fp, image.data(), kOxfordMetaColumns + scan.bins, scan.azimuths, &error);
  const bool closed = std::fclose(fp) == 0;
  if (!ok || !closed) throw std::runtime_error("cannot write " + file.string() + ": " + (ok ? "close failed" : error));
}

void write_oxford_sequence(const std::shared_ptr<const Sequence>& sequence, const std::filesystem::path& dir,
                           const std::function<void(const WriteProgress&)>& progress, unsigned jobs) {
  std::filesystem::create_directories(dir / "gt");
  std::filesystem::create_directories(dir / "radar");
  std::vector<std::int64_t> stamps_us(sequence->scan_count());
  render_scans(
      *sequence, jobs,
      [&](std::size_t k, const datasets::OwnedScan& scan) {
        stamps_us[k] = scan_file_stamp_us(scan);
        write_oxford_png(dir / "radar" / (std::to_string(stamps_us[k]) + ".png"), scan);
      },
      progress);
  std::ofstream timestamps(dir / "radar.timestamps");
  for (const std::int64_t us : stamps_us) timestamps << us << " 1\n";
  timestamps.flush();
  if (!timestamps) throw std::runtime_error("error writing " + (dir / "radar.timestamps").string());
  const auto gt = sequence->ground_truth();
  write_oxford_odometry(dir / "gt" / "radar_odometry.csv", stamps_us, gt);
  write_kitti(dir / "gt" / "poses_kitti.txt", gt);
  write_tum(dir / "gt" / "poses_tum.txt", gt);
  std::ofstream info(dir / "sequence.txt");
  const SequenceSpec& s = sequence->spec();
  info << "world " << to_string(s.world) << "\nseed " << s.seed << "\nsensor " << s.sensor << "\nclockwise "
       << (s.clockwise ? 1 : 0) << "\nmoving_vehicles " << s.moving_vehicles << "\ncrossing_vehicles "
       << s.crossing_vehicles << "\npacing_vehicles " << s.pacing_vehicles << "\nstop_every_m " << s.stop_every_m
       << "\nstop_s " << s.stop_s << "\nspeed_changes " << (s.speed_changes ? 1 : 0) << "\nmax_accel "
       << s.limits.max_accel << "\nmax_decel " << s.limits.max_decel << "\nstart_speed " << s.limits.start_speed
       << "\nrain_mm_per_h " << s.rain_mm_per_h << "\nscans " << gt.size()
       << "\ndistance_m " << sequence->trajectory().length_m() << "\nrange_resolution_m "
       << sequence->sensor().info.range_resolution_m << "\nbins " << sequence->sensor().info.bins << '\n';
}

}  // namespace cfear::sim
