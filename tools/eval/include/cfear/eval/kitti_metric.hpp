#pragma once
// The KITTI odometry metric as the devkit's evaluate_odometry.cpp computes it: path length on
// the ground truth, start frames every `step` frames, segment lengths 100…800 m, a segment ends
// at the first frame whose distance exceeds start + L (strictly); errors of (P_f⁻¹P_l)⁻¹(G_f⁻¹G_l)
// divided by L.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace cfear::eval {

inline constexpr std::array<double, 8> kKittiLengths = {100, 200, 300, 400, 500, 600, 700, 800};

struct SegmentError {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length_m = 0.0;
  double translation = 0.0;        // ‖t(E)‖ / L   (ratio; ×100 = %)
  double rotation_rad_per_m = 0.0; // angle(R(E)) / L
};

struct KittiSummary {
  std::size_t segments = 0;
  double translation_pct = 0.0;         // mean translation error ×100
  double rotation_deg_per_100m = 0.0;   // mean rotation error, rad/m · 180/π · 100
};

struct LengthSummary {
  double length_m = 0.0;
  KittiSummary summary;
};

// Cumulative path length along `poses`: d_0 = 0, d_i = d_{i-1} + ‖t_{i-1} − t_i‖.
std::vector<double> path_distances(std::span<const Eigen::Isometry3d> poses);

// All (f, L) segments. gt and est must have the same size (one pose per frame); step >= 1.
std::vector<SegmentError> kitti_segments(std::span<const Eigen::Isometry3d> gt,
                                         std::span<const Eigen::Isometry3d> est, std::size_t step = 10,
                                         std::span<const double> lengths = kKittiLengths);

// Mean over the given segments (pooled): the devkit's summary number.
KittiSummary summarize(std::span<const SegmentError> segments);

// Mean per segment length, for lengths that have segments.
std::vector<LengthSummary> summarize_by_length(std::span<const SegmentError> segments,
                                               std::span<const double> lengths = kKittiLengths);

// Rotation angle of R in radians, acos(clamp((tr R − 1)/2)).
double rotation_angle(const Eigen::Matrix3d& rotation);

}  // namespace cfear::eval
