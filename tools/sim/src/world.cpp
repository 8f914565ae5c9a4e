#include "cfear/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include "world_builders.hpp"

namespace cfear::sim {

namespace {
struct KindName {
  WorldKind kind;
  std::string_view name;
};
constexpr KindName kKindNames[] = {{WorldKind::Urban, "urban"},
                                   {WorldKind::Suburban, "suburban"},
                                   {WorldKind::OpenRoad, "open-road"},
                                   {WorldKind::Tunnel, "tunnel"},
                                   {WorldKind::Parking, "parking"}};
}  // namespace

std::optional<WorldKind> parse_world_kind(std::string_view name) noexcept {
  for (const auto& k : kKindNames) {
    if (k.name == name) return k.kind;
  }
  return std::nullopt;
}

const char* to_string(WorldKind kind) noexcept {
  for (const auto& k : kKindNames) {
    if (k.kind == kind) return k.name.data();
  }
  return "?";
}

void add_segment(std::vector<Primitive>& out, Vec2 a, Vec2 b, const Material& material) {
  Primitive p;
  p.shape = Primitive::Shape::Segment;
  p.a = a;
  p.b = b;
  p.material = material;
  out.push_back(p);
}

void add_circle(std::vector<Primitive>& out, Vec2 c, double radius, const Material& material) {
  Primitive p;
  p.shape = Primitive::Shape::Circle;
  p.a = c;
  p.b = c;
  p.radius = radius;
  p.material = material;
  out.push_back(p);
}

void add_box(std::vector<Primitive>& out, Vec2 centre, double heading, double length, double width,
             const Material& material) {
  const Vec2 f = 0.5 * length * unit(heading);
  const Vec2 l = 0.5 * width * unit(heading + kPi / 2.0);
  const Vec2 c[4] = {centre + f + l, centre - f + l, centre - f - l, centre + f - l};
  for (int i = 0; i < 4; ++i) add_segment(out, c[i], c[(i + 1) % 4], material);
}

Pose World::vehicle_pose(const MovingVehicle& v, double t_s) const noexcept {
  const double len = route.length();
  double s = v.s0 + (v.oncoming ? -1.0 : 1.0) * v.speed * t_s;
  s = std::fmod(s, len);
  if (s < 0.0) s += len;
  const PathPoint p = route.at(s);
  const Vec2 n = unit(p.heading + kPi / 2.0);
  return {p.x + v.lateral * n.x, p.y + v.lateral * n.y, p.heading + (v.oncoming ? kPi : 0.0)};
}

World make_world(WorldKind kind, std::uint64_t seed, const WorldOptions& options) {
  World world;
  world.kind = kind;
  world.seed = seed;
  Rng rng(mix_seed(seed, static_cast<std::uint64_t>(kind) + 1));
  if (kind == WorldKind::Urban || kind == WorldKind::Parking) {
    detail::build_grid_world(world, rng, options);
  } else {
    detail::build_road_world(world, rng, options);
  }
  // Moving traffic: half with the route direction (right lane), half oncoming (left lane).
  const bool parking = kind == WorldKind::Parking;
  for (std::uint32_t i = 0; i < options.moving_vehicles; ++i) {
    MovingVehicle v;
    v.s0 = rng.uniform(0.0, world.route.length());
    v.oncoming = (i % 2) == 1;
    v.speed = parking ? rng.uniform(1.5, 4.0) : rng.uniform(6.0, 14.0);
    v.lateral = (v.oncoming ? 1.0 : -1.0) * (parking ? 2.3 : 3.5);
    world.vehicles.push_back(v);
  }
  return world;
}

namespace detail {

RouteClearance::RouteClearance(const Path& route, double cell) : cell_(cell) {
  const double len = route.length();
  for (double s = 0.0; s <= len; s += 0.5) {
    const PathPoint p = route.at(s);
    const auto ix = static_cast<std::int64_t>(std::floor(p.x / cell_));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y / cell_));
    cells_[key(ix, iy)].push_back({p.x, p.y});
  }
}

double RouteClearance::distance(Vec2 p) const noexcept {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x / cell_));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y / cell_));
  double best = cell_;
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(key(ix + dx, iy + dy));
      if (it == cells_.end()) continue;
      for (const Vec2& q : it->second) best = std::min(best, norm(p - q));
    }
  }
  return best;
}

}  // namespace detail
}  // namespace cfear::sim
