#include "cfear/motion.hpp"

#include <cmath>

#include "cfear/se2.hpp"
#include "cfear/surface_points.hpp"

namespace cfear {

void compensate_motion(std::span<const PolarPoint> in, const Velocity2& velocity,
                       std::int64_t reference_ns, bool clockwise, bool compensate,
                       std::span<Point2> out) noexcept {
  const double sign = clockwise ? -1.0 : 1.0;
  // Points arrive grouped by azimuth: the trigonometry and the transform are computed once
  // per azimuth, not once per point.
  std::uint32_t current = 0xFFFFFFFFU;
  double c = 1.0;
  double s = 0.0;
  Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  const std::size_t n = in.size() < out.size() ? in.size() : out.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PolarPoint& p = in[i];
    if (p.azimuth != current || i == 0) {
      current = p.azimuth;
      const double a = sign * p.angle_rad;
      c = std::cos(a);
      s = std::sin(a);
      if (compensate) {
        const double dt = static_cast<double>(p.stamp_ns - reference_ns) * 1e-9;
        const SE2 motion = se2_exp(velocity, dt);
        r = motion.R();
        t = motion.t();
      }
    }
    const Eigen::Vector2d local(p.range_m * c, p.range_m * s);
    const Eigen::Vector2d q = r * local + t;
    out[i] = {q.x(), q.y(), p.intensity, static_cast<float>(static_cast<double>(p.stamp_ns - reference_ns) * 1e-9)};
  }
}

void redeskew(std::span<SurfacePoint> points, const Velocity2& from, const Velocity2& to) noexcept {
  for (SurfacePoint& sp : points) {
    const double tau = sp.time_offset_s;
    const SE2 change = se2_exp(to, tau) * se2_exp(from, tau).inverse();
    const Eigen::Matrix2d r = change.R();
    sp.mean = change * sp.mean;
    sp.normal = r * sp.normal;
    sp.covariance = r * sp.covariance * r.transpose();
  }
}

}  // namespace cfear
