#pragma once
// Pose file for test benches: one line per published scan, TUM ("t x y z qx qy qz qw") or
// KITTI (3x4 row-major [R|t]). Written by the output thread.
#include <cstdint>
#include <cstdio>
#include <string>

#include "cfear/types.hpp"

namespace cfear::daemon {

class PoseFile {
 public:
  enum class Format : std::uint8_t { Tum, Kitti };
  PoseFile(const std::string& path, Format format);  // throws std::runtime_error
  ~PoseFile();
  PoseFile(const PoseFile&) = delete;
  PoseFile& operator=(const PoseFile&) = delete;

  // false when the line could not be written (a full filesystem: ENOSPC); errno says why.
  bool write(std::int64_t stamp_ns, const cfear::Pose2& pose) noexcept;

 private:
  std::FILE* file_ = nullptr;
  Format format_;
};

}  // namespace cfear::daemon
