#pragma once
// Hand-built trajectories for the evaluation tests.
#include <cstddef>
#include <functional>

#include "cfear/datasets/trajectory.hpp"

namespace cfear::test {

// n frames along +x, `spacing` metres apart, with yaw(i) from `yaw` (identity when null).
inline datasets::Trajectory straight_line(std::size_t n, double spacing = 1.0, double scale = 1.0,
                                          const std::function<double(std::size_t)>& yaw = nullptr) {
  datasets::Trajectory t;
  for (std::size_t i = 0; i < n; ++i)
    t.poses.push_back(datasets::planar_pose(scale * spacing * static_cast<double>(i), 0.0, yaw ? yaw(i) : 0.0));
  return t;
}

// A circle of radius r driven at `step` metres per frame, heading along the tangent.
inline datasets::Trajectory circle(std::size_t n, double radius, double step) {
  datasets::Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = step * static_cast<double>(i) / radius;
    t.poses.push_back(datasets::planar_pose(radius * std::sin(a), radius * (1.0 - std::cos(a)), a));
  }
  return t;
}

}  // namespace cfear::test
