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
                                   {WorldKind::Parking, "parking"},
                                   {WorldKind::Posts, "posts"}};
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
  detail::add_traffic(world, rng, options);
  detail::add_driving_plan(world, options);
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
