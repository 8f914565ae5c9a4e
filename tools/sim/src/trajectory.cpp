#include "cfear/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cfear::sim {

Trajectory::Trajectory(const Path& route, std::vector<TrajectorySample> samples, std::int64_t start_ns,
                       std::int64_t dt_ns)
    : route_(&route), samples_(std::move(samples)), start_ns_(start_ns), dt_ns_(dt_ns) {
  if (samples_.empty()) samples_.push_back({});
}

std::int64_t Trajectory::end_ns() const noexcept {
  return start_ns_ + dt_ns_ * static_cast<std::int64_t>(samples_.size() - 1);
}

double Trajectory::length_m() const noexcept { return samples_.back().s - samples_.front().s; }

TrajectorySample Trajectory::sample_at(std::int64_t t_ns) const noexcept {
  const std::int64_t rel = std::clamp(t_ns - start_ns_, std::int64_t{0}, end_ns() - start_ns_);
  const auto i = static_cast<std::size_t>(rel / dt_ns_);
  if (i + 1 >= samples_.size()) return samples_.back();
  const double f = static_cast<double>(rel % dt_ns_) / static_cast<double>(dt_ns_);
  const TrajectorySample& a = samples_[i];
  const TrajectorySample& b = samples_[i + 1];
  return {a.s + f * (b.s - a.s), a.v + f * (b.v - a.v), a.accel + f * (b.accel - a.accel),
          a.yaw_rate + f * (b.yaw_rate - a.yaw_rate)};
}

Pose Trajectory::pose_at(std::int64_t t_ns) const noexcept {
  const PathPoint p = route_->at(sample_at(t_ns).s);
  return {p.x, p.y, p.heading};
}

namespace {

// Highest speed allowed by curvature (looking 2 m either side) and the driver's speed zones at
// every `step` metres, then lowered so it can always be reached by braking at `decel`.
std::vector<double> speed_limits(const World& world, const TrajectoryLimits& lim, double vmax, double step,
                                 double decel) {
  const Path& route = world.route;
  const auto n = static_cast<std::size_t>(route.length() / step) + 1;
  std::vector<double> v(n + 1, vmax);
  auto zone = world.speed_zones.begin();
  double cruise = vmax;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * step;
    for (; zone != world.speed_zones.end() && zone->s <= s; ++zone) cruise = zone->fraction * vmax;
    v[i] = cruise;
    double k = 0.0;
    for (double d = -2.0; d <= 2.0; d += 0.5) k = std::max(k, std::abs(route.at(s + d).curvature));
    if (k > 1e-9) v[i] = std::min({cruise, std::sqrt(lim.max_lateral_accel / k), lim.max_yaw_rate / k});
  }
  v[n] = 0.0;  // the route ends at a standstill
  for (std::size_t i = n; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * decel * step));
  return v;
}

}  // namespace

Trajectory make_trajectory(const World& world, const TrajectoryLimits& lim, std::int64_t start_ns,
                           double max_duration_s, std::int64_t dt_ns) {
  const double vmax = lim.obey_world_speed_limit ? std::min(lim.max_speed, world.speed_limit) : lim.max_speed;
  const double plan_decel = 0.8 * lim.max_decel;  // margin for the jerk-limited controller
  const double step = 0.5;
  const std::vector<double> vlim = speed_limits(world, lim, vmax, step, plan_decel);
  const double len = world.route.length();
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  const double jerk = 4.0;  // m/s^3

  std::vector<TrajectorySample> out;
  double s = 0.0;
  double v = 0.0;
  double a = 0.0;
  std::size_t next_stop = 0;
  double hold = -1.0;  // remaining standstill time, < 0 when driving
  const auto allowed = [&](double at) {
    const double u = std::clamp(at / step, 0.0, static_cast<double>(vlim.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(u), vlim.size() - 2);
    const double f = u - static_cast<double>(i);
    double lim_v = vlim[i] + f * (vlim[i + 1] - vlim[i]);
    if (next_stop < world.stops.size()) {
      lim_v = std::min(lim_v, std::sqrt(2.0 * plan_decel * std::max(0.0, world.stops[next_stop].s - at)));
    }
    return lim_v;
  };
  v = std::min(lim.start_speed, allowed(0.0));  // a flying start, when asked for
  const double max_t = max_duration_s > 0.0 ? max_duration_s : 1e9;
  for (double t = 0.0; t <= max_t; t += dt) {
    out.push_back({s, v, a, v * world.route.at(s).curvature});
    if (hold >= 0.0) {
      hold -= dt;
      a = 0.0;
      if (hold < 0.0) ++next_stop;
      continue;
    }
    // Look ahead by the time the jerk limit needs to build up full braking.
    const double target = std::min(allowed(s + v * dt), allowed(s + v * 0.7));
    double a_cmd = std::clamp((target - v) / dt, -lim.max_decel, lim.max_accel);
    // Ease off early enough that the jerk-limited ramp down does not overshoot the target.
    if (target > v) a_cmd = std::min(a_cmd, std::sqrt(2.0 * jerk * (target - v)));
    // Smooth (jerk-limited) unless the speed is well over what is allowed.
    if (v < target + 0.3) a_cmd = std::clamp(a_cmd, a - jerk * dt, a + jerk * dt);
    double v_new = std::max(0.0, v + a_cmd * dt);
    if (a_cmd > 0.0) v_new = std::min(v_new, std::max(v, target));  // never accelerate past the limit
    a = (v_new - v) / dt;
    s += 0.5 * (v + v_new) * dt;
    v = v_new;
    const bool stop_pending = next_stop < world.stops.size();
    // Arrived: the controller brought the speed to zero at (or just before) the stop.
    if (stop_pending && world.stops[next_stop].s - s < 0.5 && v == 0.0) {
      a = 0.0;
      hold = world.stops[next_stop].duration_s;
    }
    if (s >= len || (len - s < 0.5 && v == 0.0)) break;
  }
  return Trajectory(world.route, std::move(out), start_ns, dt_ns);
}

}  // namespace cfear::sim
