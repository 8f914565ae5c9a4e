#pragma once
// Reads Navtech's own `.colraw` recordings. Each record is
//   length u32 LE | type u8 | top u32 | bottom u32 | one full Colossus message (22-byte header)
// The public descriptions do not say whether `length` counts the 9 bytes after it, so the
// reader takes the message size from the Colossus header itself and accepts either meaning.
// The meaning of top/bottom is not documented; timestamps come from the messages.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cfear/capture/byte_stream.hpp"

namespace cfear::capture {

class ColrawReader final : public ByteStream {
 public:
  explicit ColrawReader(const std::filesystem::path& path);
  ~ColrawReader() override;
  ColrawReader(const ColrawReader&) = delete;
  ColrawReader& operator=(const ColrawReader&) = delete;

  bool next(Chunk& out) override;
  const std::string& truncation() const noexcept override { return truncation_; }
  const char* format_name() const noexcept override { return "colraw"; }
  std::uint64_t records_read() const noexcept { return records_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t offset_ = 0;
  std::uint64_t records_ = 0;
  std::string truncation_;
};

// True when `head` (the first bytes of a file) looks like a .colraw record.
bool looks_like_colraw(const std::uint8_t* head, std::size_t size) noexcept;

}  // namespace cfear::capture
