#include <catch2/catch.hpp>

#include <cmath>

#include "cfear/sim/trajectory.hpp"
#include "cfear/sim/world.hpp"

using namespace cfear::sim;

namespace {
struct Extremes {
  double v_max = 0.0;
  double v_min = 1e9;
  double yaw_rate = 0.0;
  double accel = 0.0;
  double decel = 0.0;
  double lateral = 0.0;
  double standstill_s = 0.0;
};

Extremes measure(const Trajectory& t) {
  Extremes e;
  const auto& s = t.samples();
  const double dt = static_cast<double>(t.dt_ns()) * 1e-9;
  double still = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    e.v_max = std::max(e.v_max, s[i].v);
    e.v_min = std::min(e.v_min, s[i].v);
    e.yaw_rate = std::max(e.yaw_rate, std::abs(s[i].yaw_rate));
    e.lateral = std::max(e.lateral, std::abs(s[i].v * s[i].yaw_rate));
    const double a = (s[i].v - s[i - 1].v) / dt;
    e.accel = std::max(e.accel, a);
    e.decel = std::max(e.decel, -a);
    still = s[i].v == 0.0 ? still + dt : 0.0;
    e.standstill_s = std::max(e.standstill_s, still);
  }
  return e;
}
}  // namespace

TEST_CASE("trajectories respect speed and yaw-rate and acceleration limits in every world") {
  const TrajectoryLimits lim;
  for (const auto kind : {WorldKind::Urban, WorldKind::Suburban, WorldKind::OpenRoad, WorldKind::Tunnel,
                          WorldKind::Parking, WorldKind::Posts}) {
    WorldOptions o;
    o.route_length_m = 1200.0;
    const World w = make_world(kind, 11, o);
    const Trajectory t = make_trajectory(w, lim, 0);
    const Extremes e = measure(t);
    INFO(to_string(kind) << ": vmax " << e.v_max << " yaw " << rad2deg(e.yaw_rate) << " acc " << e.accel
                         << " dec " << e.decel << " lat " << e.lateral);
    CHECK(e.v_min >= 0.0);
    CHECK(e.v_max <= std::min(lim.max_speed, w.speed_limit) + 1e-9);
    CHECK(e.yaw_rate <= lim.max_yaw_rate * 1.02);
    CHECK(e.accel <= lim.max_accel + 1e-6);
    CHECK(e.decel <= lim.max_decel + 1e-6);
    CHECK(e.lateral <= lim.max_lateral_accel * 1.1);
    CHECK(t.length_m() > 0.98 * w.route.length());
    CHECK(e.v_max > 0.5 * std::min(lim.max_speed, w.speed_limit));  // it does drive
  }
}

TEST_CASE("urban and parking sequences stop and stand still and parking turns hard") {
  WorldOptions o;
  o.route_length_m = 1500.0;
  const World urban = make_world(WorldKind::Urban, 5, o);
  REQUIRE_FALSE(urban.stops.empty());
  CHECK(measure(make_trajectory(urban, {}, 0)).standstill_s >= 1.9);
  const World parking = make_world(WorldKind::Parking, 5, o);
  const Extremes p = measure(make_trajectory(parking, {}, 0));
  CHECK(p.standstill_s >= 0.9);
  CHECK(rad2deg(p.yaw_rate) > 25.0);
}

TEST_CASE("lower limits are obeyed too and the check trips on the default trajectory") {
  WorldOptions o;
  o.route_length_m = 1000.0;
  const World w = make_world(WorldKind::Suburban, 2, o);
  TrajectoryLimits slow;
  slow.max_speed = 5.0;
  slow.max_yaw_rate = deg2rad(10.0);
  const Extremes e = measure(make_trajectory(w, slow, 0));
  CHECK(e.v_max <= 5.0 + 1e-9);
  CHECK(rad2deg(e.yaw_rate) <= 10.2);
  const Extremes d = measure(make_trajectory(w, {}, 0));
  CHECK((d.v_max > 5.0 || rad2deg(d.yaw_rate) > 10.2));
}

TEST_CASE("pose_at interpolates continuously and clamps outside the trajectory") {
  WorldOptions o;
  o.route_length_m = 500.0;
  const World w = make_world(WorldKind::OpenRoad, 3, o);
  const Trajectory t = make_trajectory(w, {}, 1000);
  const Pose a = t.pose_at(t.start_ns() + 20'000'000'000);
  const Pose b = t.pose_at(t.start_ns() + 20'000'500'000);
  CHECK(std::hypot(b.x - a.x, b.y - a.y) < 20.0 * 0.5e-3 + 1e-6);
  const Pose before = t.pose_at(0);
  const Pose first = t.pose_at(t.start_ns());
  CHECK(before.x == first.x);
  CHECK(before.y == first.y);
}
