#pragma once
// Ground-truth pose files of the radar datasets. KITTI and TUM pose files are read by
// cfear::eval (cfear/eval/pose_io.hpp). All throw SourceError naming the file and line.
#include <filesystem>

#include "cfear/datasets/trajectory.hpp"

namespace cfear::datasets {

// Oxford gt/radar_odometry.csv: relative poses of each (source) scan in the previous
// (destination) scan's frame, chained T_abs = T_abs · T_rel. The first pose is the identity at
// the first row's destination time; stamps are the *_radar_timestamp columns (µs) when present.
Trajectory read_oxford_odometry(const std::filesystem::path& file);

// Boreas applanix/radar_poses.csv: "t,x,y,z,vx,vy,vz,r,p,y,wz,wy,wx" in ENU, R = Rz(y)Ry(p)Rx(r).
Trajectory read_boreas_poses(const std::filesystem::path& file);

// MulRan global_pose.csv: "ns, r00,r01,r02,tx, r10,…,tz" (3×4 row-major, UTM).
Trajectory read_mulran_poses(const std::filesystem::path& file);

// Roll, pitch, yaw (rad) to R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace cfear::datasets
