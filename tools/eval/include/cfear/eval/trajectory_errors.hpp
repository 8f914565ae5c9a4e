#pragma once
// Relative pose error between consecutive frames, and absolute trajectory error after a
// least-squares SE(2) alignment.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace cfear::eval {

// The error of one consecutive pair: E_i = (G_i⁻¹G_{i+1})⁻¹(P_i⁻¹P_{i+1}), ‖t(E_i)‖ (which is
// also ‖t(P_i⁻¹P_{i+1}) − t(G_i⁻¹G_{i+1})‖) and the rotation angle of E_i (|Δyaw| for planar poses).
struct PairError {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
};

std::vector<PairError> pair_errors(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est);

// RPE over consecutive frames: the pair errors summarised.
struct RelativeError {
  std::size_t pairs = 0;
  double mean_translation_m = 0.0;
  double median_translation_m = 0.0;
  double max_translation_m = 0.0;
  double rmse_translation_m = 0.0;
  double mean_rotation_deg = 0.0;
  double median_rotation_deg = 0.0;
  double max_rotation_deg = 0.0;
  // The first pair apart from the others: in a run's estimate it is the registration made
  // before any velocity was known, which should be as accurate as the later ones.
  double first_translation_m = 0.0;
  double first_rotation_deg = 0.0;
  double later_mean_translation_m = 0.0;  // pairs 2.. (0 with fewer than two pairs)
  double later_mean_rotation_deg = 0.0;
};

RelativeError relative_pose_error(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est);

// The planar rigid motion that maps estimated positions onto ground truth: p_gt ≈ R(yaw)·p + t.
struct Se2Alignment {
  double yaw = 0.0;
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
};

// Closed-form least squares over the x-y positions (Umeyama/Kabsch in 2-D, no scale).
Se2Alignment align_se2(std::span<const Eigen::Isometry3d> gt, std::span<const Eigen::Isometry3d> est);

struct AbsoluteError {
  std::size_t poses = 0;
  double rmse_m = 0.0;
  double max_m = 0.0;
  Se2Alignment alignment;
};

AbsoluteError absolute_trajectory_error(std::span<const Eigen::Isometry3d> gt,
                                        std::span<const Eigen::Isometry3d> est);

}  // namespace cfear::eval
