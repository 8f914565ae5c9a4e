#include "cfear/capture/colraw_reader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "bytes.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::capture {

using datasets::SourceError;

namespace {
constexpr std::size_t kPrefix = 13;  // length, type, top, bottom
constexpr std::size_t kColossusHeader = 22;
constexpr std::array<std::uint8_t, 16> kSignature{0x00, 0x01, 0x03, 0x03, 0x07, 0x07, 0x0F, 0x0F,
                                                  0x1F, 0x1F, 0x3F, 0x3F, 0x7F, 0x7F, 0xFE, 0xFE};
constexpr std::uint32_t kMaxPayload = 1u << 20;
}  // namespace

bool looks_like_colraw(const std::uint8_t* head, std::size_t size) noexcept {
  return size >= kPrefix + 16 && std::equal(kSignature.begin(), kSignature.end(), head + kPrefix);
}

ColrawReader::ColrawReader(const std::filesystem::path& path) : path_(path.string()) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) throw SourceError(path_ + ": cannot open: " + std::strerror(errno));
  std::array<std::uint8_t, kPrefix + 16> head{};
  const std::size_t got = std::fread(head.data(), 1, head.size(), file_);
  std::rewind(file_);
  if (got == 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw SourceError(path_ + ": empty file");
  }
  if (got == head.size() && !looks_like_colraw(head.data(), got)) {
    std::fclose(file_);
    file_ = nullptr;
    throw SourceError(path_ + ": not a .colraw recording (no Colossus signature after the first record header)");
  }
}

ColrawReader::~ColrawReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool ColrawReader::next(Chunk& out) {
  if (file_ == nullptr || !truncation_.empty()) return false;
  std::array<std::uint8_t, kPrefix + kColossusHeader> head{};
  const std::size_t got = std::fread(head.data(), 1, head.size(), file_);
  if (got == 0) return false;
  const auto cut = [&](const std::string& what) {
    truncation_ = path_ + ": file cut off at byte " + std::to_string(offset_) + " inside record " +
                  std::to_string(records_ + 1) + " (" + what + "); replayed the " +
                  std::to_string(records_) + " complete records before it";
    return false;
  };
  if (got < head.size()) return cut("record header incomplete");
  const auto corrupt = [&](const std::string& what) {
    return SourceError(path_ + ": corrupt record " + std::to_string(records_ + 1) + " at byte " +
                       std::to_string(offset_) + ": " + what);
  };
  const std::uint8_t* msg = head.data() + kPrefix;
  if (!std::equal(kSignature.begin(), kSignature.end(), msg)) throw corrupt("no Colossus signature");
  const std::uint32_t payload = detail::load_be32(msg + 18);
  if (payload > kMaxPayload) throw corrupt("payload length " + std::to_string(payload) + " too large");
  const std::uint32_t message = static_cast<std::uint32_t>(kColossusHeader) + payload;
  const std::uint32_t length = detail::load_le32(head.data());
  if (length != message && length != message + 9 && length != message + kPrefix)
    throw corrupt("record length " + std::to_string(length) + " does not match the message size " +
                  std::to_string(message));
  buffer_.resize(message);
  std::copy(msg, msg + kColossusHeader, buffer_.begin());
  if (std::fread(buffer_.data() + kColossusHeader, 1, payload, file_) != payload)
    return cut("message incomplete");
  offset_ += kPrefix + message;
  ++records_;
  out.receive_ns = 0;
  out.bytes = std::span<const std::uint8_t>(buffer_.data(), buffer_.size());
  out.discontinuity = false;
  return true;
}

}  // namespace cfear::capture
