// Motion compensation removes a known skew, and SE(2) exp/log are inverse.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "cfear/motion.hpp"
#include "cfear/se2.hpp"

using namespace cfear;

TEST_CASE("se2 exp and log are inverse, composition and inverse agree", "[motion]") {
  const Velocity2 v{12.0, -0.5, 0.7};
  const SE2 d = se2_exp(v, 0.25);
  const Velocity2 back = se2_log(d, 0.25);
  CHECK(back.vx == Approx(v.vx));
  CHECK(back.vy == Approx(v.vy));
  CHECK(back.yaw_rate == Approx(v.yaw_rate));
  const SE2 a{1.0, 2.0, 0.3};
  const SE2 i = a * a.inverse();
  CHECK(std::abs(i.x) < 1e-12);
  CHECK(std::abs(i.y) < 1e-12);
  CHECK(std::abs(i.yaw) < 1e-12);
  CHECK(wrap_angle(3.0 * std::numbers::pi) == Approx(std::numbers::pi));
  CHECK(wrap_angle(std::nan("")) == 0.0);
  // Straight-line motion without rotation is exact.
  const SE2 s = se2_exp({10.0, 0.0, 0.0}, 0.5);
  CHECK(s.x == Approx(5.0));
  CHECK(s.y == 0.0);
}

TEST_CASE("compensation moves every point to the reference frame", "[motion]") {
  // The sensor sweeps 400 azimuths in 0.25 s at 15 m/s and 40 deg/s past static points
  // lying on a circle of radius 30 m around the reference pose.
  const Velocity2 vel{15.0, 0.0, 40.0 * std::numbers::pi / 180.0};
  const std::int64_t t_ref = 1'000'000'000;
  std::vector<PolarPoint> polar;
  std::vector<Eigen::Vector2d> truth;
  for (std::uint32_t a = 0; a < 400; ++a) {
    const std::int64_t stamp = t_ref - 125'000'000 + 625'000 * static_cast<std::int64_t>(a);
    const double dt = static_cast<double>(stamp - t_ref) * 1e-9;
    const SE2 sensor = se2_exp(vel, dt);  // pose at the azimuth time, in the reference frame
    const double phi = 2.0 * std::numbers::pi * a / 400.0;
    const Eigen::Vector2d world(30.0 * std::cos(phi), 30.0 * std::sin(phi));
    const Eigen::Vector2d local = sensor.inverse() * world;
    polar.push_back({local.norm(), std::atan2(local.y(), local.x()), stamp, 80.0F, a});
    truth.push_back(world);
  }
  std::vector<Point2> out(polar.size());
  compensate_motion(polar, vel, t_ref, false, true, out);
  double worst = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    worst = std::max(worst, (Eigen::Vector2d(out[i].x, out[i].y) - truth[i]).norm());
  }
  CHECK(worst < 1e-9);
  // Without compensation the skew is metres (about v * T / 2 at the ends of the sweep).
  compensate_motion(polar, vel, t_ref, false, false, out);
  double skew = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    skew = std::max(skew, (Eigen::Vector2d(out[i].x, out[i].y) - truth[i]).norm());
  }
  CHECK(skew > 1.5);
}

TEST_CASE("clockwise sensors mirror the angle", "[motion]") {
  const std::vector<PolarPoint> polar{{10.0, std::numbers::pi / 2.0, 0, 90.0F, 0}};
  std::vector<Point2> out(1);
  compensate_motion(polar, {}, 0, true, true, out);
  CHECK(out[0].x == Approx(0.0).margin(1e-12));
  CHECK(out[0].y == Approx(-10.0));
  compensate_motion(polar, {}, 0, false, true, out);
  CHECK(out[0].y == Approx(10.0));
  CHECK(out[0].intensity == 90.0F);
}
