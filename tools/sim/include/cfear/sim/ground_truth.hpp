#pragma once
// Ground-truth files, one pose per scan at the scan's reference (mid-sweep) time, expressed in
// the frame of the first scan (the estimator's odometry frame): x forward, y left, z up, yaw
// counter-clockwise.
//  - KITTI: 12 numbers per line, the row-major 3x4 [R|t] of the pose.
//  - TUM:   "t x y z qx qy qz qw", t in seconds (ns precision).
//  - Oxford gt/radar_odometry.csv: one row per consecutive pair, the pose of the source (later)
//    scan in the destination (earlier) scan's frame, in Oxford's sensor frame (x forward, y right,
//    z down: y and yaw negated); timestamps in microseconds.
#include <filesystem>
#include <string>
#include <vector>

#include "cfear/sim/sequence.hpp"

namespace cfear::sim {

// Poses re-expressed relative to the first one.
std::vector<StampedPose> relative_to_first(const std::vector<StampedPose>& poses);

std::string kitti_line(const Pose& pose);
std::string tum_line(const StampedPose& pose);

// Throw std::runtime_error naming the file when it cannot be written.
void write_kitti(const std::filesystem::path& file, const std::vector<StampedPose>& poses);
void write_tum(const std::filesystem::path& file, const std::vector<StampedPose>& poses);
// `stamps_us[k]` is scan k's file timestamp (µs); poses in any common frame.
void write_oxford_odometry(const std::filesystem::path& file, const std::vector<std::int64_t>& stamps_us,
                           const std::vector<StampedPose>& poses);

}  // namespace cfear::sim
