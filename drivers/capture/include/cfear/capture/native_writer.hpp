#pragma once
// Writes a native capture. Each record goes to the kernel with one writev() as soon as it is
// appended: there is no user-space buffer, so a SIGTERM (or a crash) after append() returns
// loses nothing that was appended. sync() additionally asks the kernel to reach the disk.
#include <cstdint>
#include <filesystem>
#include <span>

#include "cfear/capture/native_format.hpp"

namespace cfear::capture {

class NativeWriter {
 public:
  // Creates (truncates) `path` and writes the file header. Throws std::system_error.
  NativeWriter(const std::filesystem::path& path, const native::FileHeader& header);
  ~NativeWriter();
  NativeWriter(const NativeWriter&) = delete;
  NativeWriter& operator=(const NativeWriter&) = delete;

  // Appends one record; throws std::system_error when the write fails (disk full, …).
  void append(std::int64_t receive_ns, std::span<const std::uint8_t> bytes);
  void sync();
  std::uint64_t records() const noexcept { return records_; }
  std::uint64_t bytes() const noexcept { return bytes_; }

 private:
  int fd_ = -1;
  std::uint64_t records_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace cfear::capture
