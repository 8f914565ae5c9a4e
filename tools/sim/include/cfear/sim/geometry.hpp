#pragma once
// 2-D geometry shared by the world, the trajectory and the renderer. World frame: x east,
// y north, yaw counter-clockwise from x. The sensor frame is x forward, y left.
#include <cmath>
#include <numbers>

namespace cfear::sim {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2 operator*(double s, Vec2 a) noexcept { return {s * a.x, s * a.y}; }
constexpr double dot(Vec2 a, Vec2 b) noexcept { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) noexcept { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) noexcept { return std::hypot(a.x, a.y); }
inline Vec2 unit(double angle) noexcept { return {std::cos(angle), std::sin(angle)}; }
constexpr Vec2 perp(Vec2 a) noexcept { return {-a.y, a.x}; }  // +90 deg

// SE(2) pose: the sensor's position and heading in the world.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;  // rad
};

constexpr double kPi = std::numbers::pi;
constexpr double deg2rad(double deg) noexcept { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) noexcept { return rad * 180.0 / kPi; }

inline double wrap_angle(double a) noexcept {  // to (-pi, pi]
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// a^-1 * b : b expressed in a's frame.
inline Pose between(const Pose& a, const Pose& b) noexcept {
  const double c = std::cos(a.yaw);
  const double s = std::sin(a.yaw);
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.yaw - a.yaw)};
}

// a * b : compose.
inline Pose compose(const Pose& a, const Pose& b) noexcept {
  const double c = std::cos(a.yaw);
  const double s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.yaw + b.yaw)};
}

}  // namespace cfear::sim
