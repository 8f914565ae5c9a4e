#pragma once
// Test helper: reads TUM pose files (cfeard's pose_file, `cfear replay`'s poses_tum.txt) with
// exact nanosecond stamps, and compares two of them pose for pose.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cfear::test {

struct TumPose {
  std::int64_t stamp_ns = 0;
  double x = 0, y = 0, yaw = 0;
};

inline std::vector<TumPose> read_tum_poses(const std::filesystem::path& p) {
  std::vector<TumPose> out;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string t;
    double z, qx, qy, qz, qw;
    TumPose pose;
    if (!(s >> t >> pose.x >> pose.y >> z >> qx >> qy >> qz >> qw)) continue;
    const auto dot = t.find('.');
    pose.stamp_ns = std::stoll(t.substr(0, dot)) * 1'000'000'000LL + (dot == std::string::npos ? 0 : std::stoll(t.substr(dot + 1)));
    pose.yaw = 2.0 * std::atan2(qz, qw);
    out.push_back(pose);
  }
  return out;
}

// "" when `a` and `b` hold the same stamps and poses (to `tolerance`); else the first difference.
inline std::string pose_difference(const std::vector<TumPose>& a, const std::vector<TumPose>& b,
                                   double tolerance = 1e-9) {
  if (a.size() != b.size()) return "pose counts differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double dyaw = std::remainder(a[i].yaw - b[i].yaw, 2 * M_PI);
    if (a[i].stamp_ns != b[i].stamp_ns || std::fabs(a[i].x - b[i].x) > tolerance ||
        std::fabs(a[i].y - b[i].y) > tolerance || std::fabs(dyaw) > tolerance) {
      char text[200];
      std::snprintf(text, sizeof text, "pose %zu differs: %lld %.12g %.12g %.12g vs %lld %.12g %.12g %.12g", i,
                    static_cast<long long>(a[i].stamp_ns), a[i].x, a[i].y, a[i].yaw,
                    static_cast<long long>(b[i].stamp_ns), b[i].x, b[i].y, b[i].yaw);
      return text;
    }
  }
  return "";
}

}  // namespace cfear::test
