#pragma once
// A tiny simulated Oxford-format sequence for end-to-end replay tests: a walled yard with a few
// boxes, a sensor driving a constant-velocity arc, one return per azimuth at the nearest wall.
// Not the project's simulator (tools/sim); just enough structure for the estimator to lock on.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "cfear/datasets/trajectory.hpp"
#include "cfear/eval/pose_io.hpp"
#include "radar_fixtures.hpp"

namespace cfear::test {

struct SyntheticDrive {
  std::size_t scans = 12;
  double speed_mps = 4.0;
  double yaw_rate = 0.2;          // rad/s, counter-clockwise
  bool store_clockwise = true;    // as Oxford's upside-down sensor: stored angles run clockwise
  std::uint32_t bins = 3768;
  double resolution_m = 0.0438;
  std::int64_t start_ns = 1547131046'000000000;
};

// Sensor pose t seconds after the start of the drive (unicycle on an arc from the origin).
inline Eigen::Isometry3d drive_pose(const SyntheticDrive& d, double t) {
  const double yaw = d.yaw_rate * t;
  const double x = std::abs(d.yaw_rate) < 1e-12 ? d.speed_mps * t : d.speed_mps / d.yaw_rate * std::sin(yaw);
  const double y = std::abs(d.yaw_rate) < 1e-12 ? 0.0 : d.speed_mps / d.yaw_rate * (1.0 - std::cos(yaw));
  return datasets::planar_pose(x - 20.0, y - 5.0, yaw);  // start inside the yard, off-centre
}

inline double ray_range(const Eigen::Vector2d& origin, double angle) {
  struct Wall { double x1, y1, x2, y2; };
  static const std::vector<Wall> walls = [] {
    std::vector<Wall> w = {{-45, -30, 55, -30}, {55, -30, 55, 35}, {55, 35, -45, 35}, {-45, 35, -45, -30}};
    auto box = [&w](double cx, double cy, double hx, double hy) {
      w.push_back({cx - hx, cy - hy, cx + hx, cy - hy});
      w.push_back({cx + hx, cy - hy, cx + hx, cy + hy});
      w.push_back({cx + hx, cy + hy, cx - hx, cy + hy});
      w.push_back({cx - hx, cy + hy, cx - hx, cy - hy});
    };
    box(0, 15, 5, 3);
    box(20, -12, 4, 6);
    box(-25, -20, 6, 2);
    box(35, 20, 3, 3);
    w.push_back({-10, -5, -2, -18});  // a slanted wall
    return w;
  }();
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  double best = 1e9;
  for (const auto& w : walls) {
    const Eigen::Vector2d a(w.x1, w.y1);
    const Eigen::Vector2d e = Eigen::Vector2d(w.x2, w.y2) - a;
    const double denom = dir.x() * e.y() - dir.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d ao = a - origin;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
    const double s = (ao.x() * dir.y() - ao.y() * dir.x()) / denom;
    if (t > 0.5 && s >= 0.0 && s <= 1.0) best = std::min(best, t);
  }
  return best;
}

// Writes dir/radar.timestamps + dir/radar/*.png, and the ground truth (sensor pose at each
// scan's mid-sweep time, relative to the first) as gt_tum.txt and gt_kitti.txt.
inline void write_synthetic_oxford(const std::filesystem::path& dir, const SyntheticDrive& d) {
  constexpr std::uint32_t kAzimuths = 400;
  constexpr std::int64_t kAzimuthNs = 625'000;
  std::vector<datasets::OwnedScan> scans;
  datasets::Trajectory gt;
  Eigen::Isometry3d first_mid = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < d.scans; ++k) {
    const std::int64_t scan_start = d.start_ns + static_cast<std::int64_t>(k) * kAzimuths * kAzimuthNs;
    datasets::OwnedScan scan = patterned_scan(kAzimuths, d.bins, scan_start, kAzimuthNs);
    for (std::uint32_t a = 0; a < kAzimuths; ++a) {
      const double t = static_cast<double>(scan.stamp_ns[a] - d.start_ns) * 1e-9;
      const Eigen::Isometry3d pose = drive_pose(d, t);
      const double stored = 2.0 * std::numbers::pi * scan.encoder_ticks[a] / 5600.0;
      const double ccw = d.store_clockwise ? -stored : stored;
      const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
      const double range = ray_range(pose.translation().head<2>(), yaw + ccw);
      std::uint8_t* row = scan.bins8.data() + static_cast<std::size_t>(a) * d.bins;
      for (std::uint32_t b = 0; b < d.bins; ++b) row[b] = static_cast<std::uint8_t>((a * 13 + b * 7) % 31);  // noise < 31
      const auto hit = static_cast<std::int64_t>(range / d.resolution_m);
      for (std::int64_t b = hit - 2; b <= hit + 2; ++b)
        if (b >= 0 && b < static_cast<std::int64_t>(d.bins))
          row[b] = static_cast<std::uint8_t>(b == hit ? 140 : (std::abs(b - hit) == 1 ? 110 : 75));
    }
    const std::int64_t mid = scan.stamp_ns.front() + (scan.stamp_ns.back() - scan.stamp_ns.front()) / 2;
    const Eigen::Isometry3d mid_pose = drive_pose(d, static_cast<double>(mid - d.start_ns) * 1e-9);
    if (k == 0) first_mid = mid_pose;
    gt.stamp_ns.push_back(mid);
    gt.poses.push_back(first_mid.inverse() * mid_pose);
    scans.push_back(std::move(scan));
  }
  write_oxford_folder(dir, scans);
  eval::write_tum(dir / "gt_tum.txt", gt);
  eval::write_kitti(dir / "gt_kitti.txt", gt);
}

}  // namespace cfear::test
