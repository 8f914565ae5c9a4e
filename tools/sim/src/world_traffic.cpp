// Other road users and the ego driver's plan (extra stops, speed changes). Each option draws
// from a random stream of its own, so a sequence without it is exactly what it was before.
#include <algorithm>
#include <cmath>

#include "world_builders.hpp"

namespace cfear::sim {

Pose World::vehicle_pose(const MovingVehicle& v, double t_s, double ego_s) const noexcept {
  if (v.motion == MovingVehicle::Motion::Crossing) {
    const double u = std::fmod(v.s0 + v.speed * t_s, 2.0 * v.span) - v.span;
    const Vec2 c = v.centre + u * unit(v.heading) + v.lateral * unit(v.heading + kPi / 2.0);
    return {c.x, c.y, v.heading};
  }
  const double len = route.length();
  double s = 0.0;
  double beyond = 0.0;  // pacing: how far past either end of the route, straight on
  if (v.motion == MovingVehicle::Motion::Pacing) {
    s = std::clamp(ego_s + v.s0, 0.0, len);
    beyond = ego_s + v.s0 - s;
  } else {
    s = std::fmod(v.s0 + (v.oncoming ? -1.0 : 1.0) * v.speed * t_s, len);
    if (s < 0.0) s += len;
  }
  const PathPoint p = route.at(s);
  const Vec2 c = Vec2{p.x, p.y} + beyond * unit(p.heading) + v.lateral * unit(p.heading + kPi / 2.0);
  return {c.x, c.y, p.heading + (v.oncoming ? kPi : 0.0)};
}

namespace detail {
namespace {

constexpr std::uint64_t kCrossingStream = 0xc2055ULL;
constexpr std::uint64_t kPacingStream = 0x9ace5ULL;
constexpr std::uint64_t kStopStream = 0x5709ULL;
constexpr std::uint64_t kSpeedStream = 0x5beedULL;

void add_crossing_vehicles(World& world, const WorldOptions& options, bool parking) {
  Rng rng(mix_seed(world.seed, kCrossingStream));
  for (std::uint32_t i = 0; i < options.crossing_vehicles; ++i) {
    Crossing at;
    if (!world.crossings.empty()) {
      at = world.crossings[static_cast<std::size_t>(rng.integer(0, static_cast<int>(world.crossings.size()) - 1))];
    } else {  // a road crossing the route at right angles somewhere along it
      const PathPoint p = world.route.at(rng.uniform(30.0, std::max(30.0, world.route.length() - 30.0)));
      at = {{p.x, p.y}, p.heading + kPi / 2.0};
    }
    MovingVehicle v;
    v.motion = MovingVehicle::Motion::Crossing;
    v.centre = at.centre;
    v.heading = at.heading + (rng.chance(0.5) ? 0.0 : kPi);
    v.lateral = parking ? -1.5 : -2.0;  // its right-hand lane
    v.speed = parking ? rng.uniform(2.0, 4.0) : rng.uniform(5.0, 12.0);
    v.s0 = rng.uniform(0.0, 2.0 * v.span);
    world.vehicles.push_back(v);
  }
}

void add_pacing_vehicles(World& world, const WorldOptions& options, bool parking) {
  Rng rng(mix_seed(world.seed, kPacingStream));
  for (std::uint32_t i = 0; i < options.pacing_vehicles; ++i) {
    MovingVehicle v;
    v.motion = MovingVehicle::Motion::Pacing;
    v.s0 = (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(6.0, 20.0);
    v.lateral = (i % 2 == 0 ? -1.0 : 1.0) * (parking ? 2.3 : 3.5);  // the lanes either side
    world.vehicles.push_back(v);
  }
}

}  // namespace

void add_traffic(World& world, Rng& rng, const WorldOptions& options) {
  // Along the route: half with the route direction (right lane), half oncoming (left lane).
  const bool parking = world.kind == WorldKind::Parking;
  for (std::uint32_t i = 0; i < options.moving_vehicles; ++i) {
    MovingVehicle v;
    v.s0 = rng.uniform(0.0, world.route.length());
    v.oncoming = (i % 2) == 1;
    v.speed = parking ? rng.uniform(1.5, 4.0) : rng.uniform(6.0, 14.0);
    v.lateral = (v.oncoming ? 1.0 : -1.0) * (parking ? 2.3 : 3.5);
    world.vehicles.push_back(v);
  }
  add_crossing_vehicles(world, options, parking);
  add_pacing_vehicles(world, options, parking);
}

void add_driving_plan(World& world, const WorldOptions& options) {
  const double len = world.route.length();
  if (options.stop_every_m > 0.0) {
    Rng rng(mix_seed(world.seed, kStopStream));
    const double d = options.stop_every_m;
    for (double s = d * rng.uniform(0.7, 1.3); s < len - 30.0; s += d * rng.uniform(0.7, 1.3))
      world.stops.push_back({s, options.stop_s});
    std::sort(world.stops.begin(), world.stops.end(), [](const Stop& a, const Stop& b) { return a.s < b.s; });
    // One standstill per place: a stop within 10 m of the previous one is dropped.
    std::vector<Stop> kept;
    for (const Stop& stop : world.stops)
      if (kept.empty() || stop.s - kept.back().s >= 10.0) kept.push_back(stop);
    world.stops = std::move(kept);
  }
  if (options.speed_changes) {
    // Alternately slow (a quarter to a half of the top speed) and full, every 50-120 m.
    Rng rng(mix_seed(world.seed, kSpeedStream));
    bool slow = true;
    for (double s = rng.uniform(40.0, 80.0); s < len - 50.0; s += rng.uniform(50.0, 120.0)) {
      world.speed_zones.push_back({s, slow ? rng.uniform(0.25, 0.5) : 1.0});
      slow = !slow;
    }
  }
}

}  // namespace detail
}  // namespace cfear::sim
