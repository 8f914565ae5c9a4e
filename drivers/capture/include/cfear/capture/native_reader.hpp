#pragma once
// Reads a native capture record by record. A file cut off mid-record (the writer was killed,
// the disk filled) replays up to the last complete record and reports the cut in truncation().
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cfear/capture/byte_stream.hpp"
#include "cfear/capture/native_format.hpp"

namespace cfear::capture {

class NativeReader final : public ByteStream {
 public:
  // Opens and checks the header; throws datasets::SourceError naming the file.
  explicit NativeReader(const std::filesystem::path& path);
  ~NativeReader() override;
  NativeReader(const NativeReader&) = delete;
  NativeReader& operator=(const NativeReader&) = delete;

  bool next(Chunk& out) override;
  const std::string& truncation() const noexcept override { return truncation_; }
  const char* format_name() const noexcept override { return "native capture"; }
  const native::FileHeader& header() const noexcept { return header_; }
  std::uint64_t records_read() const noexcept { return records_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  native::FileHeader header_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t offset_ = 0;
  std::uint64_t records_ = 0;
  std::string truncation_;
};

}  // namespace cfear::capture
