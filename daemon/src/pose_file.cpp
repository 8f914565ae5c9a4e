#include "cfear/daemon/pose_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cfear::daemon {

PoseFile::PoseFile(const std::string& path, Format format) : format_(format) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("pose_file.path " + path + ": " + std::strerror(errno));
}

PoseFile::~PoseFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool PoseFile::write(std::int64_t stamp_ns, const cfear::Pose2& p) noexcept {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  int n = 0;
  if (format_ == Format::Tum) {
    // Full precision (as `cfear replay` writes), so replays can be compared pose for pose.
    n = std::fprintf(file_, "%lld.%09lld %.12g %.12g 0 0 0 %.12g %.12g\n", static_cast<long long>(stamp_ns / 1'000'000'000),
                 static_cast<long long>(stamp_ns % 1'000'000'000), p.x, p.y, std::sin(p.yaw / 2), std::cos(p.yaw / 2));
  } else {
    n = std::fprintf(file_, "%.12g %.12g 0 %.12g %.12g %.12g 0 %.12g 0 0 1 0\n", c, -s, p.x, s, c, p.y);
  }
  // Clear the stream's error flag so that later lines are tried again once there is space (the
  // line that failed may be lost: the caller counts it).
  const bool ok = n > 0 && std::fflush(file_) == 0;
  if (!ok) std::clearerr(file_);
  return ok;
}

}  // namespace cfear::daemon
