#pragma once
// Small value types shared by the core's public interface.
#include <array>
#include <cstdint>

namespace cfear {

// SE(2) pose of the sensor in the odometry frame (frame of the first scan).
struct Pose2 {
  double x = 0.0;    // m
  double y = 0.0;    // m
  double yaw = 0.0;  // rad, wrapped to (-pi, pi]
};

// Velocity of the sensor expressed in its own (body) frame.
struct Velocity2 {
  double vx = 0.0;        // m/s, forward
  double vy = 0.0;        // m/s, left
  double yaw_rate = 0.0;  // rad/s, counter-clockwise
};

// Row-major 3x3 matrix over (x, y, yaw).
using Matrix3 = std::array<double, 9>;

}  // namespace cfear
