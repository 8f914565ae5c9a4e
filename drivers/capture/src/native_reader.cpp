#include "cfear/capture/native_reader.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "bytes.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::capture {

using datasets::SourceError;

NativeReader::NativeReader(const std::filesystem::path& path) : path_(path.string()) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) throw SourceError(path_ + ": cannot open: " + std::strerror(errno));
  std::array<std::uint8_t, native::kHeaderSize> h{};
  const std::size_t got = std::fread(h.data(), 1, h.size(), file_);
  const auto fail = [&](const std::string& why) {
    std::fclose(file_);
    file_ = nullptr;
    throw SourceError(path_ + ": " + why);
  };
  if (got == 0) fail("empty file (no native capture header)");
  if (got < 8 || !std::equal(native::kMagic.begin(), native::kMagic.end(), h.begin()))
    fail("not a native capture (magic \"CFEARCAP\" missing)");
  if (got < 16) fail("native capture header cut off after " + std::to_string(got) + " bytes");
  header_.version = detail::load_le32(h.data() + 8);
  header_.header_size = detail::load_le32(h.data() + 12);
  if (header_.version != native::kVersion)
    fail("unsupported native capture version " + std::to_string(header_.version));
  if (header_.header_size < native::kHeaderSize || header_.header_size > 4096)
    fail("corrupt native capture header (header length " + std::to_string(header_.header_size) + ")");
  if (got < native::kHeaderSize) fail("native capture header cut off after " + std::to_string(got) + " bytes");
  header_.start_unix_ns = static_cast<std::int64_t>(detail::load_le64(h.data() + 16));
  header_.port = detail::load_le16(h.data() + 24);
  if (header_.header_size > native::kHeaderSize &&
      std::fseek(file_, static_cast<long>(header_.header_size), SEEK_SET) != 0)
    fail("cannot skip the extended header");
  offset_ = header_.header_size;
}

NativeReader::~NativeReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool NativeReader::next(Chunk& out) {
  if (file_ == nullptr || !truncation_.empty()) return false;
  std::array<std::uint8_t, native::kRecordHeaderSize> rh{};
  const std::size_t got = std::fread(rh.data(), 1, rh.size(), file_);
  if (got == 0) return false;  // clean end between records
  const auto cut = [&](const std::string& what) {
    truncation_ = path_ + ": file cut off at byte " + std::to_string(offset_) + " inside record " +
                  std::to_string(records_ + 1) + " (" + what + "); replayed the " +
                  std::to_string(records_) + " complete records before it";
    return false;
  };
  if (got < rh.size()) return cut("record header incomplete");
  const auto stamp = static_cast<std::int64_t>(detail::load_le64(rh.data()));
  const std::uint32_t length = detail::load_le32(rh.data() + 8);
  if (length > native::kMaxRecordBytes)
    throw SourceError(path_ + ": corrupt record " + std::to_string(records_ + 1) + " at byte " +
                      std::to_string(offset_) + ": length " + std::to_string(length) +
                      " exceeds the " + std::to_string(native::kMaxRecordBytes) + "-byte limit");
  buffer_.resize(length);
  if (std::fread(buffer_.data(), 1, length, file_) != length)
    return cut("payload incomplete, " + std::to_string(length) + " bytes announced");
  offset_ += native::kRecordHeaderSize + length;
  ++records_;
  out.receive_ns = stamp;
  out.bytes = std::span<const std::uint8_t>(buffer_.data(), length);
  out.discontinuity = false;
  return true;
}

}  // namespace cfear::capture
