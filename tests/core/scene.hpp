#pragma once
// Dense point sets of walls and poles, for registration tests that bypass the radar model.
#include <cmath>
#include <numbers>
#include <vector>

#include "cfear/motion.hpp"
#include "cfear/se2.hpp"

namespace cfear::test {

// Points (in the world frame) on a few walls (with corners) and poles around the origin.
inline std::vector<Eigen::Vector2d> walls_and_poles() {
  std::vector<Eigen::Vector2d> w;
  const auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const double len = (b - a).norm();
    const int n = static_cast<int>(len / 0.1);
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
      const Eigen::Vector2d nrm = Eigen::Vector2d(-(b - a).y(), (b - a).x()).normalized();
      w.push_back(p + 0.05 * nrm);
      w.push_back(p - 0.05 * nrm);
    }
  };
  wall({-40, 15}, {40, 18});
  wall({-40, -14}, {10, -12});
  wall({10, -12}, {12, -30});
  wall({25, -16}, {60, -10});
  wall({45, 30}, {48, -5});
  wall({-30, -14}, {-32, -35});
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d c(-30.0 + 9.0 * k, k % 2 == 0 ? 8.0 : -7.0);
    for (int i = 0; i < 12; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 12.0;
      w.push_back(c + 0.4 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  return w;
}

// Points on two long straight parallel walls (a corridor along x, 11 m wide): they fix y and
// yaw, and say nothing about x.
inline std::vector<Eigen::Vector2d> corridor() {
  std::vector<Eigen::Vector2d> w;
  for (double x = -80.0; x <= 80.0; x += 0.1) {
    for (const double y : {-5.5, 5.5}) {
      w.emplace_back(x, y - 0.05);
      w.emplace_back(x, y + 0.05);
    }
  }
  return w;
}

inline std::vector<Point2> in_frame(const std::vector<Eigen::Vector2d>& world, const SE2& sensor) {
  std::vector<Point2> out;
  const SE2 inv = sensor.inverse();
  for (const auto& p : world) {
    const Eigen::Vector2d q = inv * p;
    out.push_back({q.x(), q.y(), 100.0F});
  }
  return out;
}

}  // namespace cfear::test
