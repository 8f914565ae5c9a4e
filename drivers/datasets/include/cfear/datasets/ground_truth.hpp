#pragma once
// Ground-truth pose files of the radar datasets, each read in its own frame and returned in the
// estimator's odometry frame: planar poses (x, y, yaw) of the sensor with x forward, y left, z up,
// yaw counter-clockwise seen from above (what `cfear replay` writes). KITTI and TUM pose files are
// read by cfear::eval (cfear/eval/pose_io.hpp) as they are. All throw SourceError naming the file
// and line. docs/evaluation.md says which conventions were checked on real files.
#include <filesystem>
#include <string_view>

#include "cfear/datasets/trajectory.hpp"

namespace cfear::datasets {

// Oxford gt/radar_odometry.csv: each row is the pose of the source (later) scan in the
// destination (earlier) scan's frame, in Oxford's sensor frame (x forward, y right, z down): the
// odometry-frame relative pose is (x, −y, −yaw). Rows are chained T_abs = T_abs · T_rel from the
// identity at the first row's destination time; a row whose destination is not the previous
// row's source is an error. Stamps: source_timestamp/destination_timestamp (µs), the scans'
// mid-sweep times (the *_radar_timestamp columns are the scans' file names, ≈ half a sweep earlier).
Trajectory read_oxford_odometry(const std::filesystem::path& file);

// Boreas applanix/radar_poses.csv ("GPSTime,easting,northing,altitude,…,roll,pitch,heading,…",
// GPSTime in µs, UTM/ENU, R = Rz(heading)·Ry(pitch)·Rx(roll) from the radar frame, which is
// z-down: roll ≈ ±π). The odometry-frame pose is (easting, northing, heading): heading is the
// direction of the radar's x axis whatever its roll.
Trajectory read_boreas_poses(const std::filesystem::path& file);

// MulRan global_pose.csv: "ns, r00,r01,r02,tx, r10,…,tz" (3×4 row-major, UTM, no header),
// reduced to the planar pose (tx, ty, direction of the x axis).
Trajectory read_mulran_poses(const std::filesystem::path& file);

// Whether a file's first line is the header of one of the files above.
bool is_oxford_odometry_header(std::string_view line);
bool is_boreas_poses_header(std::string_view line);

}  // namespace cfear::datasets
