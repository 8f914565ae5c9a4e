#pragma once
// SE(2) rigid transforms: the only Lie-group algebra the estimator needs. A transform maps
// points of its child frame into its parent frame: p_parent = R(yaw) p_child + t.
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "cfear/types.hpp"

namespace cfear {

inline double wrap_angle(double a) noexcept {
  if (!std::isfinite(a)) return 0.0;
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

inline Eigen::Matrix2d rotation(double yaw) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

struct SE2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  static SE2 from(const Pose2& p) noexcept { return {p.x, p.y, p.yaw}; }
  Pose2 pose() const noexcept { return {x, y, wrap_angle(yaw)}; }
  Eigen::Vector2d t() const noexcept { return {x, y}; }
  Eigen::Matrix2d R() const noexcept { return rotation(yaw); }
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const noexcept { return R() * p + t(); }

  SE2 operator*(const SE2& b) const noexcept {
    const Eigen::Vector2d tb = R() * b.t() + t();
    return {tb.x(), tb.y(), wrap_angle(yaw + b.yaw)};
  }
  SE2 inverse() const noexcept {
    const Eigen::Vector2d ti = -(R().transpose() * t());
    return {ti.x(), ti.y(), wrap_angle(-yaw)};
  }
};

// V(theta) of the SE(2) exponential: t = V(theta) * v for a twist (v, theta).
inline Eigen::Matrix2d se2_v(double theta) noexcept {
  double a;  // sin(theta)/theta
  double b;  // (1 - cos(theta))/theta
  if (std::abs(theta) < 1e-6) {
    a = 1.0 - theta * theta / 6.0;
    b = 0.5 * theta;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  }
  Eigen::Matrix2d v;
  v << a, -b, b, a;
  return v;
}

// Motion after `dt` seconds at the constant body-frame velocity `vel`.
inline SE2 se2_exp(const Velocity2& vel, double dt) noexcept {
  const double theta = vel.yaw_rate * dt;
  const Eigen::Vector2d t = se2_v(theta) * Eigen::Vector2d(vel.vx * dt, vel.vy * dt);
  return {t.x(), t.y(), theta};
}

// Constant body-frame velocity that produces `delta` in `dt` seconds (inverse of se2_exp).
inline Velocity2 se2_log(const SE2& delta, double dt) noexcept {
  if (!(dt > 0.0)) return {};
  const double theta = wrap_angle(delta.yaw);
  // V = [a -b; b a] has inverse [a b; -b a] / (a^2 + b^2).
  const Eigen::Matrix2d m = se2_v(theta);
  const double a = m(0, 0);
  const double b = m(1, 0);
  const double d = a * a + b * b;
  const Eigen::Vector2d v((a * delta.x + b * delta.y) / d, (-b * delta.x + a * delta.y) / d);
  return {v.x() / dt, v.y() / dt, theta / dt};
}

}  // namespace cfear
