// Suburban streets, open road, tunnels and the posts-only road: one long winding road. Roadside
// objects are placed in the road's own (arc length, lateral offset) coordinates and dropped where
// another part of the road passes too close.
#include <algorithm>
#include <cmath>

#include "world_builders.hpp"

namespace cfear::sim::detail {
namespace {

struct RoadFrame {
  const Path& route;
  Vec2 at(double s, double lateral) const noexcept {
    const PathPoint p = route.at(s);
    return Vec2{p.x, p.y} + lateral * unit(p.heading + kPi / 2.0);
  }
  double heading(double s) const noexcept { return route.at(s).heading; }
};

void build_route(World& world, Rng& rng, double length) {
  Path& r = world.route;
  r.straight(60.0);  // start on a straight so the first scans are unremarkable
  while (r.length() < length) {
    const double sign = rng.chance(0.5) ? 1.0 : -1.0;
    switch (world.kind) {
      case WorldKind::Suburban:
        r.straight(rng.uniform(40.0, 200.0));
        r.turn(sign * deg2rad(rng.uniform(15.0, 90.0)), rng.uniform(25.0, 120.0), 15.0);
        if (rng.chance(0.15)) world.stops.push_back({r.length() + 5.0, rng.uniform(2.0, 6.0)});
        break;
      case WorldKind::OpenRoad:
      case WorldKind::Posts:
        r.straight(rng.uniform(200.0, 600.0));
        r.turn(sign * deg2rad(rng.uniform(5.0, 40.0)), rng.uniform(200.0, 600.0), 60.0);
        break;
      default:  // tunnel
        r.straight(rng.uniform(300.0, 800.0));
        r.turn(sign * deg2rad(rng.uniform(3.0, 15.0)), rng.uniform(400.0, 1000.0), 80.0);
        break;
    }
  }
  r.straight(60.0);
}

// A line of segments following the road at a fixed lateral offset, between s0 and s1.
void road_polyline(std::vector<Primitive>& out, const RoadFrame& f, const RouteClearance& clear,
                   double s0, double s1, double lateral, double step, const Material& m) {
  for (double s = s0; s < s1; s += step) {
    const Vec2 a = f.at(s, lateral);
    const Vec2 b = f.at(std::min(s + step, s1), lateral);
    const double need = std::abs(lateral) * 0.8;
    if (clear.clear(a, need) && clear.clear(b, need)) add_segment(out, a, b, m);
  }
}

void suburban_side(std::vector<Primitive>& out, Rng& rng, const RoadFrame& f, const RouteClearance& clear,
                   double len, double side) {
  // Property lines: runs of hedge or fence with gaps (driveways).
  for (double s = rng.uniform(0.0, 10.0); s < len;) {
    const double run = rng.uniform(10.0, 40.0);
    if (rng.chance(0.5)) {
      const double lat = side * rng.uniform(6.5, 8.0);
      road_polyline(out, f, clear, s, std::min(s + run, len), lat, 2.0, materials::hedge);
      road_polyline(out, f, clear, s, std::min(s + run, len), lat + side * 0.9, 2.0, materials::hedge);
    } else {
      const double lat = side * rng.uniform(7.0, 9.0);
      road_polyline(out, f, clear, s, std::min(s + run, len), lat, 2.5, materials::fence);
      for (double q = s; q < std::min(s + run, len); q += 2.5) {
        const Vec2 c = f.at(q, lat);
        if (clear.clear(c, 5.0)) add_circle(out, c, 0.05, materials::pole);
      }
    }
    s += run + rng.uniform(4.0, 15.0);
  }
  // Trees on the verge.
  for (double s = rng.uniform(0.0, 20.0); s < len; s += rng.uniform(8.0, 30.0)) {
    const Vec2 c = f.at(s, side * rng.uniform(5.0, 6.0));
    if (!clear.clear(c, 4.5)) continue;
    add_circle(out, c, rng.uniform(0.15, 0.35), materials::tree_trunk);
    add_circle(out, c, rng.uniform(1.5, 2.5), materials::canopy);
  }
  // Houses behind the property line.
  for (double s = rng.uniform(0.0, 30.0); s < len; s += rng.uniform(22.0, 40.0)) {
    const Vec2 c = f.at(s, side * rng.uniform(15.0, 24.0));
    if (!clear.clear(c, 12.0)) continue;
    add_box(out, c, f.heading(s) + rng.uniform(-0.15, 0.15), rng.uniform(8.0, 14.0), rng.uniform(8.0, 12.0),
            materials::building);
  }
  // The odd parked car, lamp post and letter box.
  for (double s = rng.uniform(0.0, 40.0); s < len; s += rng.uniform(30.0, 90.0)) {
    const Vec2 c = f.at(s, side * 4.3);
    if (clear.clear(c, 3.5)) add_box(out, c, f.heading(s), 4.5, 1.8, materials::car);
  }
  for (double s = rng.uniform(0.0, 30.0); s < len; s += rng.uniform(25.0, 45.0)) {
    const Vec2 c = f.at(s, side * 5.2);
    if (clear.clear(c, 4.0)) add_circle(out, c, 0.1, materials::pole);
  }
}

void open_road_side(std::vector<Primitive>& out, Rng& rng, const RoadFrame& f, const RouteClearance& clear,
                    double len, double side) {
  for (double s = rng.uniform(0.0, 50.0); s < len; s += 50.0) {  // delineator posts
    const Vec2 c = f.at(s, side * 6.0);
    if (clear.clear(c, 5.0)) add_circle(out, c, 0.06, materials::reflector_post);
  }
  for (double s = rng.uniform(0.0, 300.0); s < len; s += rng.uniform(150.0, 400.0)) {  // signs
    const Vec2 c = f.at(s, side * 7.0);
    if (!clear.clear(c, 5.5)) continue;
    add_circle(out, c, 0.08, materials::pole);
    const Vec2 along = unit(f.heading(s));
    add_segment(out, c + 0.6 * perp(along) - 0.1 * along, c - 0.6 * perp(along) - 0.1 * along, materials::sign);
  }
  for (double s = rng.uniform(0.0, 400.0); s < len; s += rng.uniform(200.0, 600.0)) {  // guard rails
    const double run = rng.uniform(50.0, 200.0);
    road_polyline(out, f, clear, s, std::min(s + run, len), side * 5.0, 4.0, materials::guard_rail);
    for (double q = s; q < std::min(s + run, len); q += 4.0) {
      const Vec2 c = f.at(q, side * 5.1);
      if (clear.clear(c, 4.0)) add_circle(out, c, 0.06, materials::guard_rail);
    }
  }
  for (double s = rng.uniform(0.0, 150.0); s < len; s += rng.uniform(60.0, 250.0)) {  // tree clumps
    const double lat = side * rng.uniform(12.0, 45.0);
    const int n = rng.integer(3, 10);
    for (int k = 0; k < n; ++k) {
      const Vec2 c = f.at(s + rng.uniform(-12.0, 12.0), lat + rng.uniform(-5.0, 5.0));
      if (!clear.clear(c, 8.0)) continue;
      add_circle(out, c, rng.uniform(0.2, 0.4), materials::tree_trunk);
      add_circle(out, c, rng.uniform(2.0, 3.5), materials::canopy);
    }
  }
  for (double s = rng.uniform(0.0, 500.0); s < len; s += rng.uniform(400.0, 900.0)) {  // farm buildings
    const Vec2 c = f.at(s, side * rng.uniform(30.0, 80.0));
    if (clear.clear(c, 25.0)) {
      add_box(out, c, f.heading(s) + rng.uniform(-0.5, 0.5), rng.uniform(12.0, 30.0), rng.uniform(8.0, 15.0),
              materials::building);
    }
  }
}

// The sparsest road: delineator posts every 50 m on both sides (placed with a metre of slack
// along the road and 0.3 m across it, as real ones are), and nothing else.
void posts_side(std::vector<Primitive>& out, Rng& rng, const RoadFrame& f, const RouteClearance& clear,
                double len, double side) {
  for (double s = rng.uniform(0.0, 50.0); s < len; s += 50.0) {
    const Vec2 c = f.at(s + rng.uniform(-1.0, 1.0), side * (6.0 + rng.uniform(-0.3, 0.3)));
    if (clear.clear(c, 5.0)) add_circle(out, c, 0.06, materials::reflector_post);
  }
}

// A road tunnel: smooth walls along the whole route, so the walls constrain only the
// cross-track position and the heading; along the track there are only the sparse fixtures a
// real tunnel has (emergency niches about every 150 m, alternating sides, and a wall-mounted
// cabinet or sign about every 60 m). Most of a scan therefore says nothing about along-track
// motion: the world tests an estimator's handling of a nearly degenerate corridor.
void tunnel_side(std::vector<Primitive>& out, Rng& rng, const RoadFrame& f, const RouteClearance& clear,
                 double len, double side) {
  constexpr double kWall = 5.5, kNicheDepth = 1.2, kNicheLength = 2.5, kStep = 4.0;
  std::vector<double> niches;  // start arc lengths on this side
  for (double s = (side > 0 ? 40.0 : 115.0) + rng.uniform(-10.0, 10.0); s + kNicheLength < len;
       s += 150.0 + rng.uniform(-15.0, 15.0))
    niches.push_back(s);
  const auto in_niche = [&](double a, double b) {
    for (const double n : niches)
      if (b > n && a < n + kNicheLength) return true;
    return false;
  };
  for (double s = 0.0; s < len; s += kStep) {  // the wall, open where a niche is
    const double e = std::min(s + kStep, len);
    if (!in_niche(s, e)) {
      road_polyline(out, f, clear, s, e, side * kWall, kStep, materials::concrete_wall);
      continue;
    }
    for (const double n : niches) {  // the wall up to and after the niche
      if (s < n && n < e) road_polyline(out, f, clear, s, n, side * kWall, kStep, materials::concrete_wall);
      if (s < n + kNicheLength && n + kNicheLength < e)
        road_polyline(out, f, clear, n + kNicheLength, e, side * kWall, kStep, materials::concrete_wall);
    }
  }
  for (const double n : niches) {  // the recess: two side faces and the back
    const double back = side * (kWall + kNicheDepth);
    add_segment(out, f.at(n, side * kWall), f.at(n, back), materials::concrete_wall);
    add_segment(out, f.at(n + kNicheLength, back), f.at(n + kNicheLength, side * kWall), materials::concrete_wall);
    road_polyline(out, f, clear, n, n + kNicheLength, back, kNicheLength, materials::concrete_wall);
  }
  for (double s = rng.uniform(0.0, 60.0); s < len; s += 60.0 + rng.uniform(-10.0, 10.0)) {  // cabinets, signs
    if (in_niche(s - 1.0, s + 1.0)) continue;
    const Vec2 c = f.at(s, side * (kWall - 0.25));
    if (clear.clear(c, 4.0)) add_circle(out, c, 0.2, materials::sign);
  }
}

}  // namespace

void build_road_world(World& world, Rng& rng, const WorldOptions& options) {
  build_route(world, rng, options.route_length_m);
  world.speed_limit = world.kind == WorldKind::Suburban ? 12.0 : 20.0;
  const RouteClearance clear(world.route);
  const RoadFrame frame{world.route};
  const double len = world.route.length();
  auto& out = world.primitives;
  switch (world.kind) {
    case WorldKind::Suburban:
      suburban_side(out, rng, frame, clear, len, 1.0);
      suburban_side(out, rng, frame, clear, len, -1.0);
      break;
    case WorldKind::OpenRoad:
      open_road_side(out, rng, frame, clear, len, 1.0);
      open_road_side(out, rng, frame, clear, len, -1.0);
      break;
    case WorldKind::Posts:
      posts_side(out, rng, frame, clear, len, 1.0);
      posts_side(out, rng, frame, clear, len, -1.0);
      break;
    default:
      tunnel_side(out, rng, frame, clear, len, 1.0);
      tunnel_side(out, rng, frame, clear, len, -1.0);
      break;
  }
}

}  // namespace cfear::sim::detail
