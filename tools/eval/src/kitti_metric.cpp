#include "cfear/eval/kitti_metric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cfear::eval {

double rotation_angle(const Eigen::Matrix3d& rotation) {
  const double d = 0.5 * (rotation.trace() - 1.0);
  return std::acos(std::clamp(d, -1.0, 1.0));
}

std::vector<double> path_distances(std::span<const Eigen::Isometry3d> poses) {
  std::vector<double> distances(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i)
    distances[i] = distances[i - 1] + (poses[i - 1].translation() - poses[i].translation()).norm();
  return distances;
}

std::vector<SegmentError> kitti_segments(std::span<const Eigen::Isometry3d> gt,
                                         std::span<const Eigen::Isometry3d> est, std::size_t step,
                                         std::span<const double> lengths) {
  if (gt.size() != est.size()) throw std::invalid_argument("kitti_segments: gt and est differ in size");
  if (step == 0) throw std::invalid_argument("kitti_segments: step must be >= 1");
  const std::vector<double> distance = path_distances(gt);
  std::vector<SegmentError> segments;
  for (std::size_t first = 0; first < gt.size(); first += step) {
    for (const double length : lengths) {
      // First frame strictly beyond first + length (distances are non-decreasing).
      const auto it = std::upper_bound(distance.begin() + static_cast<std::ptrdiff_t>(first), distance.end(),
                                       distance[first] + length);
      if (it == distance.end()) continue;
      const auto last = static_cast<std::size_t>(it - distance.begin());
      const Eigen::Isometry3d delta_est = est[first].inverse() * est[last];
      const Eigen::Isometry3d delta_gt = gt[first].inverse() * gt[last];
      const Eigen::Isometry3d error = delta_est.inverse() * delta_gt;
      segments.push_back({first, last, length, error.translation().norm() / length,
                          rotation_angle(error.linear()) / length});
    }
  }
  return segments;
}

KittiSummary summarize(std::span<const SegmentError> segments) {
  KittiSummary summary;
  summary.segments = segments.size();
  if (segments.empty()) return summary;
  double t = 0.0;
  double r = 0.0;
  for (const auto& s : segments) {
    t += s.translation;
    r += s.rotation_rad_per_m;
  }
  const auto n = static_cast<double>(segments.size());
  summary.translation_pct = 100.0 * t / n;
  summary.rotation_deg_per_100m = r / n * 180.0 / std::numbers::pi * 100.0;
  return summary;
}

std::vector<LengthSummary> summarize_by_length(std::span<const SegmentError> segments,
                                               std::span<const double> lengths) {
  std::vector<LengthSummary> out;
  std::vector<SegmentError> of_length;
  for (const double length : lengths) {
    of_length.clear();
    for (const auto& s : segments)
      if (s.length_m == length) of_length.push_back(s);
    if (!of_length.empty()) out.push_back({length, summarize(of_length)});
  }
  return out;
}

}  // namespace cfear::eval
