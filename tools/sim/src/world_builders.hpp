#pragma once
// Internal to the world generators.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "cfear/sim/rng.hpp"
#include "cfear/sim/world.hpp"

namespace cfear::sim::detail {

// Answers "is this point at least d metres from the route?" so objects are never placed on
// the road, also where a route passes the same place twice.
class RouteClearance {
 public:
  explicit RouteClearance(const Path& route, double cell = 10.0);
  double distance(Vec2 p) const noexcept;  // to the nearest route sample, capped at one cell
  bool clear(Vec2 p, double d) const noexcept { return distance(p) >= d; }

 private:
  std::int64_t key(std::int64_t ix, std::int64_t iy) const noexcept { return ix * 73856093 ^ iy * 19349663; }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<Vec2>> cells_;
};

// Urban blocks and parking lots: a street grid, a random walk along it.
void build_grid_world(World& world, Rng& rng, const WorldOptions& options);
// Suburban streets, open road, tunnels and the posts-only road: one long winding road with
// roadside objects.
void build_road_world(World& world, Rng& rng, const WorldOptions& options);

// Moving vehicles along the route (drawn from `rng`, as they always were), then the crossing
// and pacing ones (from streams of their own, so adding them changes nothing else).
void add_traffic(World& world, Rng& rng, const WorldOptions& options);
// The stop-and-go stops and the speed changes of `options` (streams of their own).
void add_driving_plan(World& world, const WorldOptions& options);

}  // namespace cfear::sim::detail
