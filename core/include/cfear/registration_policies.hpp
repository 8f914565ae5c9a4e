#pragma once
// The interchangeable pieces of the registration, each a small policy:
//  - costs: every cost is a Mahalanobis distance between the mapped source mean
//    q = R(yaw) p + t and the target mean, e^2 = (q - mu)^T Omega (q - mu). The cost only
//    decides the target's information Omega: P2L n n^T, P2P I, P2D (reg I + Sigma)^-1 (the
//    hybrid: n n^T / (reg + lambda_min) for line-like targets). One residual loop serves all.
//  - losses: robust cost rho(e) and its IRLS weight rho'(e)/e, evaluated on e^2;
//  - weights: CFEAR's similarity weight of a correspondence (or 1).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "cfear/config.hpp"
#include "cfear/lanes.hpp"
#include "cfear/surface_points.hpp"

namespace cfear {

// Omega of a target surface point (already in the odometry frame) for `cost`.
inline Eigen::Matrix2d target_information(Cost cost, const SurfacePoint& t, double regularization,
                                          double line_condition) noexcept {
  switch (cost) {
    case Cost::P2L:
      return t.normal * t.normal.transpose();
    case Cost::P2P:
      return Eigen::Matrix2d::Identity();
    case Cost::Hybrid: {
      const Eigen2 e = eigen_symmetric(t.covariance);
      if (e.lambda_max > line_condition * std::max(e.lambda_min, 1e-12)) {
        // A line: only the distance along the normal is measured.
        return e.v_min * e.v_min.transpose() / (regularization + std::max(e.lambda_min, 0.0));
      }
      [[fallthrough]];
    }
    case Cost::P2D: {
      const Eigen::Matrix2d c = regularization * Eigen::Matrix2d::Identity() + t.covariance;
      const double det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
      if (!(det > 0.0) || !std::isfinite(det)) return Eigen::Matrix2d::Identity();
      Eigen::Matrix2d inv;
      inv << c(1, 1), -0.5 * (c(0, 1) + c(1, 0)), -0.5 * (c(0, 1) + c(1, 0)), c(0, 0);
      return inv / det;
    }
  }
  return Eigen::Matrix2d::Identity();
}

// One correspondence at pose (yaw given as cos/sin, translation tx, ty): source mean p in the
// scan frame, target mean mu and information Omega (o00, o01, o11) in the odometry frame.
// d = R p + t - mu, e^2 = d^T Omega d; the Gauss-Newton pieces with J = [I | dR/dyaw p]:
// g = J^T Omega d, H = J^T Omega J (upper triangle h00 h01 h02 h11 h12 h22).
template <typename T>
struct TermPieces {
  T e2;
  T g0, g1, g2;
  T h00, h01, h02, h11, h12, h22;
};
// T: double, or Lanes for two correspondences at once.
template <typename T>
inline TermPieces<T> point_to_target(T c, T s, T tx, T ty, T px, T py, T mux, T muy, T o00, T o01, T o11) noexcept {
  const T dx = c * px - s * py + tx - mux;
  const T dy = s * px + c * py + ty - muy;
  const T mx = -s * px - c * py;
  const T my = c * px - s * py;
  const T ux = o00 * dx + o01 * dy;  // Omega d
  const T uy = o01 * dx + o11 * dy;
  const T vx = o00 * mx + o01 * my;  // Omega m
  const T vy = o01 * mx + o11 * my;
  return {dx * ux + dy * uy, ux, uy, mx * ux + my * uy, o00, o01, vx, o11, vy, mx * vx + my * vy};
}

// Robust losses: rho(e) with rho(e) ~ e^2 / 2 near zero, and the IRLS weight rho'(e) / e,
// both from e^2 (no square root on the common path); T: double or Lanes. curvature(e^2) is
// 4 d^2 rho / d(e^2)^2: the cost's true Hessian is weight H + curvature g g^T (IRLS keeps the
// first term only), which the covariance needs.
struct QuadraticLoss {
  explicit QuadraticLoss(double /*scale*/) noexcept {}
  template <typename T>
  T weight(T /*e2*/) const noexcept {
    return T{} + 1.0;
  }
  template <typename T>
  T cost(T e2) const noexcept {
    return 0.5 * e2;
  }
  template <typename T>
  T curvature(T /*e2*/) const noexcept {
    return T{};
  }
};

struct HuberLoss {
  explicit HuberLoss(double delta) noexcept : delta_(delta), delta2_(delta * delta) {}
  template <typename T>
  T weight(T e2) const noexcept {
    return select(e2 <= delta2_, T{} + 1.0, delta_ / lane_sqrt(e2));
  }
  template <typename T>
  T cost(T e2) const noexcept {
    return select(e2 <= delta2_, 0.5 * e2, delta_ * (lane_sqrt(e2) - 0.5 * delta_));
  }
  template <typename T>
  T curvature(T e2) const noexcept {
    return select(e2 <= delta2_, T{}, -delta_ / (e2 * lane_sqrt(e2)));
  }

 private:
  double delta_;
  double delta2_;
};

struct CauchyLoss {
  explicit CauchyLoss(double c) noexcept : half_c2_(0.5 * c * c), inv_c2_(1.0 / (c * c)) {}
  template <typename T>
  T weight(T e2) const noexcept {
    return 1.0 / (1.0 + e2 * inv_c2_);
  }
  template <typename T>
  T cost(T e2) const noexcept {
    const T u = e2 * inv_c2_;
    // Near zero 1 + u rounds away the digits of u; there ln(1 + u) = u - u^2/2 + u^3/3 to 1e-12.
    return half_c2_ * select(u < 1e-4, u * (1.0 - u * (0.5 - u * (1.0 / 3.0))), log_at_least_one(1.0 + u));
  }
  template <typename T>
  T curvature(T e2) const noexcept {
    const T w = weight(e2);
    return -2.0 * inv_c2_ * w * w;
  }

 private:
  double half_c2_;
  double inv_c2_;
};

// The same by name, on the residual norm e (tests and callers outside the solver loop).
inline double robust_cost(Loss loss, double scale, double e) noexcept {
  switch (loss) {
    case Loss::Huber:
      return HuberLoss(scale).cost(e * e);
    case Loss::Cauchy:
      return CauchyLoss(scale).cost(e * e);
    case Loss::None:
      break;
  }
  return QuadraticLoss(scale).cost(e * e);
}
inline double robust_weight(Loss loss, double scale, double e) noexcept {
  switch (loss) {
    case Loss::Huber:
      return HuberLoss(scale).weight(e * e);
    case Loss::Cauchy:
      return CauchyLoss(scale).weight(e * e);
    case Loss::None:
      break;
  }
  return QuadraticLoss(scale).weight(e * e);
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
