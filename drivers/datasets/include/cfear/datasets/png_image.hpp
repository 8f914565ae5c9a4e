#pragma once
// 8-bit grayscale PNG files (libpng's simplified API): the storage format of Oxford, Boreas,
// MulRan and RADIATE radar scans, and of the simulator's output.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace cfear::datasets {

struct GrayImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> pixels;  // height rows of width bytes

  std::uint8_t at(std::uint32_t row, std::uint32_t col) const noexcept {
    return pixels[static_cast<std::size_t>(row) * width + col];
  }
};

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// Reads an 8-bit grayscale PNG into `out` (its buffer is reused). Throws SourceError naming the
// file when it is missing, not a PNG, truncated, colour or 16-bit.
void read_gray_png(const std::filesystem::path& file, GrayImage& out);

// Width and height from the header only.
ImageSize read_png_size(const std::filesystem::path& file);

// Writes `image` as an 8-bit grayscale PNG; throws SourceError naming the file on failure.
void write_gray_png(const std::filesystem::path& file, const GrayImage& image);

}  // namespace cfear::datasets
