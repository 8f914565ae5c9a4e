#pragma once
// A trajectory as read from a ground-truth or pose file: one rigid pose per frame, with
// per-frame times when the format carries them (KITTI files do not).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace cfear::datasets {

struct Trajectory {
  std::vector<std::int64_t> stamp_ns;      // empty, or one UNIX ns stamp per pose
  std::vector<Eigen::Isometry3d> poses;    // pose of the sensor (or vehicle) in a fixed frame

  bool has_stamps() const noexcept { return !stamp_ns.empty(); }
  std::size_t size() const noexcept { return poses.size(); }
};

// SE(2) pose (x, y, yaw about z) as a 3-D isometry with z = 0.
inline Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  return pose;
}

}  // namespace cfear::datasets
