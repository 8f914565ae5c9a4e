#pragma once
// The interchangeable pieces of the registration, each a small policy:
//  - costs:  residual and analytic Jacobian w.r.t. (x, y, yaw) of one correspondence;
//  - losses: robust cost rho(e) and its IRLS weight rho'(e)/e on the residual norm e;
//  - weights: CFEAR's similarity weight of a correspondence (or 1).
// A source surface point with mean p (scan frame) maps to q = R(yaw) p + t in the odometry
// frame; dq/dyaw = R'(yaw) p.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "cfear/config.hpp"

namespace cfear {

// What a cost needs from a target surface point (already in the odometry frame).
struct TargetView {
  const Eigen::Vector2d& mean;
  const Eigen::Vector2d& normal;
  const Eigen::Matrix2d& whitening;  // P2D: W with W^T W = (reg I + Sigma_t)^-1
};

struct PointToLine {
  static constexpr int kDim = 1;
  using Residual = Eigen::Matrix<double, 1, 1>;
  using Jacobian = Eigen::Matrix<double, 1, 3>;
  static void eval(const Eigen::Vector2d& q, const Eigen::Vector2d& dq_dyaw, const TargetView& t,
                   Residual& r, Jacobian& j) noexcept {
    r(0) = t.normal.dot(q - t.mean);
    j << t.normal.x(), t.normal.y(), t.normal.dot(dq_dyaw);
  }
};

struct PointToPoint {
  static constexpr int kDim = 2;
  using Residual = Eigen::Vector2d;
  using Jacobian = Eigen::Matrix<double, 2, 3>;
  static void eval(const Eigen::Vector2d& q, const Eigen::Vector2d& dq_dyaw, const TargetView& t,
                   Residual& r, Jacobian& j) noexcept {
    r = q - t.mean;
    j << 1.0, 0.0, dq_dyaw.x(), 0.0, 1.0, dq_dyaw.y();
  }
};

struct PointToDistribution {
  static constexpr int kDim = 2;
  using Residual = Eigen::Vector2d;
  using Jacobian = Eigen::Matrix<double, 2, 3>;
  static void eval(const Eigen::Vector2d& q, const Eigen::Vector2d& dq_dyaw, const TargetView& t,
                   Residual& r, Jacobian& j) noexcept {
    r = t.whitening * (q - t.mean);
    Eigen::Matrix<double, 2, 3> raw;
    raw << 1.0, 0.0, dq_dyaw.x(), 0.0, 1.0, dq_dyaw.y();
    j = t.whitening * raw;
  }
};

// rho(e) with rho(e) ~ e^2 / 2 near zero.
inline double robust_cost(Loss loss, double scale, double e) noexcept {
  switch (loss) {
    case Loss::Huber:
      return e <= scale ? 0.5 * e * e : scale * (e - 0.5 * scale);
    case Loss::Cauchy:
      return 0.5 * scale * scale * std::log1p((e * e) / (scale * scale));
    case Loss::None:
      break;
  }
  return 0.5 * e * e;
}

// IRLS weight rho'(e) / e.
inline double robust_weight(Loss loss, double scale, double e) noexcept {
  switch (loss) {
    case Loss::Huber:
      return e <= scale ? 1.0 : scale / e;
    case Loss::Cauchy:
      return 1.0 / (1.0 + (e * e) / (scale * scale));
    case Loss::None:
      break;
  }
  return 1.0;
}

// CFEAR's Sim(x, y) = 2 min(x, y) / (x + y), in [0, 1]; 1 for x == y.
inline double similarity(double a, double b) noexcept {
  const double s = a + b;
  return s > 0.0 ? 2.0 * std::min(a, b) / s : 1.0;
}

// "Option 4": similar point counts, planarity and normal directions (|cos| of the angle
// between the normals, already >= the agreement threshold) all raise the weight.
inline double correspondence_weight(Weighting w, double count_s, double count_t, double planarity_s,
                                    double planarity_t, double normal_cos) noexcept {
  if (w == Weighting::Uniform) return 1.0;
  return similarity(count_s, count_t) * similarity(planarity_s, planarity_t) * std::abs(normal_cos);
}

}  // namespace cfear
