#include "cfear/capture/native_writer.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>

#include "bytes.hpp"

namespace cfear::capture {
namespace {

// Writes every byte of the iovecs, retrying on EINTR (a signal arriving mid-write must not
// lose the record) and on short writes.
void write_all(int fd, iovec* iov, int count, const char* what) {
  while (count > 0) {
    const ssize_t n = ::writev(fd, iov, count);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category(), what);
    }
    auto left = static_cast<std::size_t>(n);
    while (count > 0 && left >= iov->iov_len) {
      left -= iov->iov_len;
      ++iov;
      --count;
    }
    if (count > 0) {
      iov->iov_base = static_cast<std::uint8_t*>(iov->iov_base) + left;
      iov->iov_len -= left;
    }
  }
}

}  // namespace

NativeWriter::NativeWriter(const std::filesystem::path& path, const native::FileHeader& header) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "cannot create " + path.string());
  std::array<std::uint8_t, native::kHeaderSize> h{};
  std::copy(native::kMagic.begin(), native::kMagic.end(), h.begin());
  detail::store_le32(h.data() + 8, native::kVersion);
  detail::store_le32(h.data() + 12, native::kHeaderSize);
  detail::store_le64(h.data() + 16, static_cast<std::uint64_t>(header.start_unix_ns));
  detail::store_le16(h.data() + 24, header.port);
  iovec iov{h.data(), h.size()};
  try {
    write_all(fd_, &iov, 1, "cannot write capture header");
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

NativeWriter::~NativeWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void NativeWriter::append(std::int64_t receive_ns, std::span<const std::uint8_t> bytes) {
  std::array<std::uint8_t, native::kRecordHeaderSize> rh{};
  detail::store_le64(rh.data(), static_cast<std::uint64_t>(receive_ns));
  detail::store_le32(rh.data() + 8, static_cast<std::uint32_t>(bytes.size()));
  std::array<iovec, 2> iov{iovec{rh.data(), rh.size()},
                           iovec{const_cast<std::uint8_t*>(bytes.data()), bytes.size()}};
  write_all(fd_, iov.data(), bytes.empty() ? 1 : 2, "cannot write capture record");
  ++records_;
  bytes_ += bytes.size();
}

void NativeWriter::sync() {
  if (::fsync(fd_) != 0) throw std::system_error(errno, std::generic_category(), "fsync of capture");
}

}  // namespace cfear::capture
