#include "cfear/sim/path.hpp"

#include <algorithm>
#include <cmath>

namespace cfear::sim {

Path::Path(double ds, PathPoint start) : ds_(ds) { points_.push_back(start); }

void Path::step(double k_next) {
  const PathPoint& p = points_.back();
  // Trapezoidal heading (exact for linear curvature), midpoint position.
  const double heading = p.heading + 0.5 * (p.curvature + k_next) * ds_;
  const double mid = 0.5 * (p.heading + heading);
  points_.push_back({p.x + ds_ * std::cos(mid), p.y + ds_ * std::sin(mid), heading, k_next});
}

void Path::ramp(double length, double k_end) {
  const auto n = static_cast<long>(std::lround(length / ds_));
  const double k0 = points_.back().curvature;
  for (long i = 1; i <= n; ++i) {
    step(k0 + (k_end - k0) * static_cast<double>(i) / static_cast<double>(n));
  }
}

void Path::straight(double length) {
  if (points_.back().curvature != 0.0) ramp(0.0, 0.0);
  const auto n = static_cast<long>(std::lround(length / ds_));
  for (long i = 0; i < n; ++i) step(0.0);
}

void Path::turn(double angle, double radius, double transition) {
  if (angle == 0.0) return;
  // The two clothoids turn by k*transition together; the arc supplies the rest.
  transition = std::min(transition, std::abs(angle) * radius);
  const auto n_ramp = std::max(1L, std::lround(transition / ds_));
  const double arc = std::abs(angle) * radius - static_cast<double>(n_ramp) * ds_;
  const auto n_arc = std::max(0L, std::lround(arc / ds_));
  // Curvature chosen so the discrete heading change is exactly `angle`.
  const double k = angle / (ds_ * static_cast<double>(n_ramp + n_arc));
  const double k0 = points_.back().curvature;
  for (long i = 1; i <= n_ramp; ++i) {
    step(k0 + (k - k0) * static_cast<double>(i) / static_cast<double>(n_ramp));
  }
  for (long i = 0; i < n_arc; ++i) step(k);
  for (long i = 1; i <= n_ramp; ++i) {
    step(k * (1.0 - static_cast<double>(i) / static_cast<double>(n_ramp)));
  }
}

double Path::quarter_turn_extent(double radius, double transition, double ds) {
  Path p(ds);
  p.turn(kPi / 2.0, radius, transition);
  return p.points().back().x;  // == .y by symmetry
}

double Path::length() const noexcept {
  return ds_ * static_cast<double>(points_.size() - 1);
}

PathPoint Path::at(double s) const noexcept {
  if (points_.size() < 2) return points_.front();
  const double u = std::clamp(s / ds_, 0.0, static_cast<double>(points_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), points_.size() - 2);
  const double f = u - static_cast<double>(i);
  const PathPoint& a = points_[i];
  const PathPoint& b = points_[i + 1];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.heading + f * (b.heading - a.heading),
          a.curvature + f * (b.curvature - a.curvature)};
}

}  // namespace cfear::sim
