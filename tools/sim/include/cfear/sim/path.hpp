#pragma once
// A drivable route: a curve sampled by arc length with heading and curvature. Routes are built
// from curvature ramps (clothoids), so heading and yaw rate are continuous.
#include <cstdint>
#include <vector>

#include "cfear/sim/geometry.hpp"

namespace cfear::sim {

struct PathPoint {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;    // rad, unwrapped (continuous along the path)
  double curvature = 0.0;  // 1/m, positive = turning left
};

class Path {
 public:
  explicit Path(double ds = 0.05, PathPoint start = {});

  // Appends a piece whose curvature changes linearly from the current value to `k_end`
  // over `length` metres (k_end == current: a circular arc or a straight).
  void ramp(double length, double k_end);
  void straight(double length);
  // A turn by `angle` rad (sign = direction) with radius `radius`, entered and left through
  // clothoids of length `transition`.
  void turn(double angle, double radius, double transition);
  // Distance travelled along the entry direction (and sideways) by turn(±pi/2, radius,
  // transition), so grid routes can place turns around intersections exactly.
  static double quarter_turn_extent(double radius, double transition, double ds);

  double length() const noexcept;
  double ds() const noexcept { return ds_; }
  // Interpolated point at arc length s (clamped to [0, length]).
  PathPoint at(double s) const noexcept;
  const std::vector<PathPoint>& points() const noexcept { return points_; }

 private:
  void step(double k_next);
  double ds_;
  std::vector<PathPoint> points_;
};

}  // namespace cfear::sim
