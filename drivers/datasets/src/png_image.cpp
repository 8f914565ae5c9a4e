#include "cfear/datasets/png_image.hpp"

#include <png.h>

#include <cstring>
#include <string>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::datasets {
namespace {

// Owns a png_image for the duration of one read, freeing libpng's state on every path.
struct PngReader {
  png_image image;
  PngReader() {
    std::memset(&image, 0, sizeof(image));
    image.version = PNG_IMAGE_VERSION;
  }
  ~PngReader() { png_image_free(&image); }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& why) {
  throw SourceError(file.string() + ": " + why);
}

void begin(PngReader& reader, const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) fail(file, "no such file");
  if (png_image_begin_read_from_file(&reader.image, file.c_str()) == 0)
    fail(file, std::string("unreadable PNG (") + reader.image.message + ")");
}

}  // namespace

ImageSize read_png_size(const std::filesystem::path& file) {
  PngReader reader;
  begin(reader, file);
  return {reader.image.width, reader.image.height};
}

void read_gray_png(const std::filesystem::path& file, GrayImage& out) {
  PngReader reader;
  begin(reader, file);
  const png_uint_32 format = reader.image.format;
  if ((format & PNG_FORMAT_FLAG_COLOR) != 0U) fail(file, "expected a grayscale PNG, found colour");
  if ((format & PNG_FORMAT_FLAG_LINEAR) != 0U) fail(file, "expected an 8-bit PNG, found 16-bit");
  reader.image.format = PNG_FORMAT_GRAY;
  out.width = reader.image.width;
  out.height = reader.image.height;
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height);
  if (png_image_finish_read(&reader.image, nullptr, out.pixels.data(),
                            static_cast<png_int_32>(out.width), nullptr) == 0)
    fail(file, std::string("truncated or corrupt PNG (") + reader.image.message + ")");
}

void write_gray_png(const std::filesystem::path& file, const GrayImage& image) {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    fail(file, "image buffer does not match its width and height");
  PngReader writer;
  writer.image.width = image.width;
  writer.image.height = image.height;
  writer.image.format = PNG_FORMAT_GRAY;
  if (png_image_write_to_file(&writer.image, file.c_str(), 0, image.pixels.data(),
                              static_cast<png_int_32>(image.width), nullptr) == 0)
    fail(file, std::string("cannot write PNG (") + writer.image.message + ")");
}

}  // namespace cfear::datasets
