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

void PoseFile::write(std::int64_t stamp_ns, const cfear::Pose2& p) noexcept {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  if (format_ == Format::Tum) {
    // Full precision (as `cfear replay` writes), so replays can be compared pose for pose.
    std::fprintf(file_, "%lld.%09lld %.12g %.12g 0 0 0 %.12g %.12g\n", static_cast<long long>(stamp_ns / 1'000'000'000),
                 static_cast<long long>(stamp_ns % 1'000'000'000), p.x, p.y, std::sin(p.yaw / 2), std::cos(p.yaw / 2));
  } else {
    std::fprintf(file_, "%.12g %.12g 0 %.12g %.12g %.12g 0 %.12g 0 0 1 0\n", c, -s, p.x, s, c, p.y);
  }
  std::fflush(file_);
}

}  // namespace cfear::daemon
