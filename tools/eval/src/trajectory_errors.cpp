#include "cfear/eval/trajectory_errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "cfear/eval/kitti_metric.hpp"

namespace cfear::eval {
namespace {

void require_same_size(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw std::invalid_argument(std::string(what) + ": gt and est differ in size");
}

// Of a non-empty list; the mean of the two middle values for an even count.
double median(std::vector<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

}  // namespace

std::vector<PairError> pair_errors(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est) {
  require_same_size(gt.size(), est.size(), "pair_errors");
  std::vector<PairError> out;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const Eigen::Isometry3d error = (gt[i].inverse() * gt[i + 1]).inverse() * (est[i].inverse() * est[i + 1]);
    out.push_back({error.translation().norm(), rotation_angle(error.linear()) * 180.0 / std::numbers::pi});
  }
  return out;
}

RelativeError relative_pose_error(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est) {
  const auto pairs = pair_errors(gt, est);
  RelativeError out;
  out.pairs = pairs.size();
  if (pairs.empty()) return out;
  std::vector<double> t;
  std::vector<double> r;
  double squares = 0.0;
  for (const auto& p : pairs) {
    t.push_back(p.translation_m);
    r.push_back(p.rotation_deg);
    squares += p.translation_m * p.translation_m;
  }
  const auto n = static_cast<double>(pairs.size());
  out.mean_translation_m = std::accumulate(t.begin(), t.end(), 0.0) / n;
  out.mean_rotation_deg = std::accumulate(r.begin(), r.end(), 0.0) / n;
  out.rmse_translation_m = std::sqrt(squares / n);
  out.median_translation_m = median(t);
  out.median_rotation_deg = median(r);
  out.max_translation_m = *std::max_element(t.begin(), t.end());
  out.max_rotation_deg = *std::max_element(r.begin(), r.end());
  out.first_translation_m = t.front();
  out.first_rotation_deg = r.front();
  if (pairs.size() > 1) {
    out.later_mean_translation_m = (out.mean_translation_m * n - t.front()) / (n - 1.0);
    out.later_mean_rotation_deg = (out.mean_rotation_deg * n - r.front()) / (n - 1.0);
  }
  return out;
}

Eigen::Vector2d Se2Alignment::apply(const Eigen::Vector2d& p) const {
  return Eigen::Rotation2Dd(yaw) * p + translation;
}

Se2Alignment align_se2(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est) {
  require_same_size(gt.size(), est.size(), "align_se2");
  Se2Alignment out;
  if (gt.empty()) return out;
  Eigen::Vector2d mean_gt = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_est = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < gt.size(); ++i) {
    mean_gt += gt[i].translation().head<2>();
    mean_est += est[i].translation().head<2>();
  }
  mean_gt /= static_cast<double>(gt.size());
  mean_est /= static_cast<double>(gt.size());
  // Maximise Σ q·R p over centred pairs: tan(yaw) = Σ(p × q) / Σ(p · q).
  double dot = 0.0;
  double cross = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Vector2d p = est[i].translation().head<2>() - mean_est;
    const Eigen::Vector2d q = gt[i].translation().head<2>() - mean_gt;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
  }
  out.yaw = std::atan2(cross, dot);
  out.translation = mean_gt - Eigen::Rotation2Dd(out.yaw) * mean_est;
  return out;
}

AbsoluteError absolute_trajectory_error(std::span<const Eigen::Isometry3d> gt,
                                        std::span<const Eigen::Isometry3d> est) {
  AbsoluteError out;
  out.alignment = align_se2(gt, est);
  out.poses = gt.size();
  double squares = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double e =
        (out.alignment.apply(est[i].translation().head<2>()) - gt[i].translation().head<2>()).norm();
    squares += e * e;
    out.max_m = std::max(out.max_m, e);
  }
  if (!gt.empty()) out.rmse_m = std::sqrt(squares / static_cast<double>(gt.size()));
  return out;
}

}  // namespace cfear::eval
