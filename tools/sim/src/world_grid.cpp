// Urban blocks and parking lots. Both are a rectangular grid of streets (aisles); the route is
// a random walk over the grid's intersections with clothoid turns, so it always stays on a
// street and objects placed inside blocks can never block it.
#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "world_builders.hpp"

namespace cfear::sim::detail {
namespace {

struct GridParams {
  double block_x = 110.0;     // street spacing along x
  double block_y = 90.0;      // street spacing along y
  double half_width = 8.0;    // street half width (centre line to kerb)
  double turn_radius = 9.0;
  double transition = 6.0;
  double p_straight = 0.5;    // at an intersection; the rest split left/right
  double p_stop = 0.25;       // stop at an intersection
  double stop_min_s = 2.0;
  double stop_max_s = 8.0;
  double speed_limit = 14.0;
};

GridParams params_for(WorldKind kind, Rng& rng) {
  GridParams g;
  if (kind == WorldKind::Parking) {
    g.block_x = 17.0;  // two rows of 5 m deep bays back to back + a 7 m aisle
    g.block_y = rng.uniform(40.0, 55.0);
    g.half_width = 3.5;
    g.turn_radius = 4.5;
    g.transition = 2.0;
    g.p_straight = 0.3;
    g.p_stop = 0.3;
    g.stop_min_s = 1.0;
    g.stop_max_s = 5.0;
    g.speed_limit = 6.0;
  } else {
    g.block_x = rng.uniform(90.0, 130.0);
    g.block_y = rng.uniform(70.0, 110.0);
  }
  return g;
}

// Random walk over intersections. Directions: 0 = +x, 1 = +y, 2 = -x, 3 = -y.
void build_route(World& world, Rng& rng, const GridParams& g, double length) {
  const double d_turn = Path::quarter_turn_extent(g.turn_radius, g.transition, world.route.ds());
  int dir = 0;
  bool turned_last = false;  // the previous node's turn already used d_turn of this street
  while (world.route.length() < length) {
    const double u = rng.uniform();
    const int turn = u < g.p_straight ? 0 : (u < g.p_straight + 0.5 * (1.0 - g.p_straight) ? 1 : -1);
    const double block = (dir % 2 == 0) ? g.block_x : g.block_y;
    const double run = block - (turned_last ? d_turn : 0.0) - (turn != 0 ? d_turn : 0.0);
    world.route.straight(run);
    // The intersection this street leads to, and the street crossing it there.
    const PathPoint end = world.route.at(world.route.length());
    world.crossings.push_back(
        {Vec2{end.x, end.y} + (turn != 0 ? d_turn : 0.0) * unit(end.heading), end.heading + kPi / 2.0});
    if (rng.chance(g.p_stop)) {
      world.stops.push_back({world.route.length(), rng.uniform(g.stop_min_s, g.stop_max_s)});
    }
    if (turn != 0) {
      world.route.turn(turn * kPi / 2.0, g.turn_radius, g.transition);
      dir = (dir + turn + 4) % 4;
    }
    turned_last = turn != 0;
  }
}

// Blocks within sensor range of the route.
std::set<std::pair<long, long>> blocks_near_route(const Path& route, const GridParams& g, double reach) {
  std::set<std::pair<long, long>> blocks;
  const auto rx = static_cast<long>(std::ceil(reach / g.block_x));
  const auto ry = static_cast<long>(std::ceil(reach / g.block_y));
  for (double s = 0.0; s <= route.length(); s += 10.0) {
    const PathPoint p = route.at(s);
    const auto bx = static_cast<long>(std::floor(p.x / g.block_x));
    const auto by = static_cast<long>(std::floor(p.y / g.block_y));
    for (long i = bx - rx; i <= bx + rx; ++i) {
      for (long j = by - ry; j <= by + ry; ++j) blocks.insert({i, j});
    }
  }
  return blocks;
}

// One side of an urban block: facades with random setbacks, alleys, and the kerb objects.
// `a` -> `b` runs along the kerb with the block interior on the left.
void urban_side(std::vector<Primitive>& out, Rng& rng, Vec2 a, Vec2 b, const GridParams& g,
                const RouteClearance& clear) {
  const double len = norm(b - a);
  const Vec2 along = (1.0 / len) * (b - a);
  const Vec2 inward = perp(along);
  const double sidewalk = 3.0;
  // Facades.
  double s = 0.0;
  double prev_setback = -1.0;
  while (s < len) {
    const double piece = std::min(rng.uniform(8.0, 35.0), len - s);
    if (piece > 3.0 && rng.chance(0.3)) {  // alley or open lot, with trees and a building behind
      const double gap = std::min(len - s, rng.uniform(4.0, 25.0));
      for (double q = s + 2.0; q < s + gap - 2.0; q += rng.uniform(4.0, 9.0)) {
        const Vec2 c = a + q * along + rng.uniform(sidewalk + 2.0, 20.0) * inward;
        add_circle(out, c, rng.uniform(0.15, 0.35), materials::tree_trunk);
        add_circle(out, c, rng.uniform(1.5, 3.0), materials::canopy);
      }
      const double back = rng.uniform(15.0, 30.0);
      add_segment(out, a + s * along + back * inward, a + (s + gap) * along + back * inward, materials::building);
      s += gap;
      prev_setback = -1.0;
      continue;
    }
    const double setback = sidewalk + (rng.chance(0.6) ? 0.0 : rng.uniform(0.5, 6.0));
    const Vec2 p0 = a + s * along + setback * inward;
    const Vec2 p1 = a + (s + piece) * along + setback * inward;
    add_segment(out, p0, p1, materials::building);
    if (prev_setback >= 0.0 && prev_setback != setback) {
      add_segment(out, a + s * along + prev_setback * inward, p0, materials::building);
    }
    // Occasional facade detail: a pillar or balcony corner that sticks out.
    if (piece > 12.0 && rng.chance(0.4)) {
      const Vec2 c = a + (s + rng.uniform(2.0, piece - 2.0)) * along + (setback - 0.3) * inward;
      add_circle(out, c, 0.3, materials::concrete_wall);
    }
    prev_setback = setback;
    s += piece;
  }
  // Kerb: parked cars in 6 m slots (not near the intersections), poles and signs.
  for (double q = 14.0; q + 6.0 < len - 14.0; q += 6.0) {
    if (!rng.chance(0.45)) continue;
    const Vec2 c = a + (q + 3.0 + rng.uniform(-0.5, 0.5)) * along + (-1.1 + rng.uniform(-0.2, 0.2)) * inward;
    if (!clear.clear(c, 3.2)) continue;
    add_box(out, c, std::atan2(along.y, along.x) + rng.uniform(-0.05, 0.05), rng.uniform(4.0, 4.9),
            rng.uniform(1.7, 1.95), materials::car);
  }
  for (double q = rng.uniform(5.0, 20.0); q < len - 3.0; q += rng.uniform(15.0, 35.0)) {
    const Vec2 c = a + q * along + 0.8 * inward;
    if (!clear.clear(c, 2.5)) continue;
    add_circle(out, c, rng.uniform(0.08, 0.18), materials::pole);
    if (rng.chance(0.3)) {
      const Vec2 plate = c + 0.1 * inward;
      add_segment(out, plate - 0.35 * along, plate + 0.35 * along, materials::sign);
    }
    if (rng.chance(0.2)) add_circle(out, a + (q + 5.0) * along + 1.5 * inward, 0.25, materials::tree_trunk);
  }
  (void)g;
}

void urban_block(std::vector<Primitive>& out, Rng& rng, long i, long j, const GridParams& g,
                 const RouteClearance& clear) {
  const double x0 = static_cast<double>(i) * g.block_x + g.half_width;
  const double x1 = static_cast<double>(i + 1) * g.block_x - g.half_width;
  const double y0 = static_cast<double>(j) * g.block_y + g.half_width;
  const double y1 = static_cast<double>(j + 1) * g.block_y - g.half_width;
  // Counter-clockwise around the block keeps the interior on the left of every side.
  urban_side(out, rng, {x0, y0}, {x1, y0}, g, clear);
  urban_side(out, rng, {x1, y0}, {x1, y1}, g, clear);
  urban_side(out, rng, {x1, y1}, {x0, y1}, g, clear);
  urban_side(out, rng, {x0, y1}, {x0, y0}, g, clear);
}

// A parking block: two rows of perpendicular bays back to back along y, light poles, islands.
void parking_block(std::vector<Primitive>& out, Rng& rng, long i, long j, const GridParams& g,
                   const RouteClearance& clear) {
  const double x0 = static_cast<double>(i) * g.block_x + g.half_width;
  const double x1 = static_cast<double>(i + 1) * g.block_x - g.half_width;
  const double y0 = static_cast<double>(j) * g.block_y + g.half_width + 0.5;
  const double y1 = static_cast<double>(j + 1) * g.block_y - g.half_width - 0.5;
  const double xm = 0.5 * (x0 + x1);
  const double bay = 2.6;
  const bool island = rng.chance(0.15);
  for (double y = y0 + 1.0; y + bay <= y1 - 1.0; y += bay) {
    for (const double side : {-1.0, 1.0}) {
      if (island || !rng.chance(0.7)) continue;
      const Vec2 c{xm + side * (2.55 + rng.uniform(-0.25, 0.1)), y + 0.5 * bay + rng.uniform(-0.15, 0.15)};
      if (!clear.clear(c, 3.0)) continue;
      add_box(out, c, rng.uniform(-0.06, 0.06), rng.uniform(4.0, 4.9), rng.uniform(1.7, 1.95), materials::car);
    }
  }
  if (island) {
    add_segment(out, {xm, y0 + 1.0}, {xm, y1 - 1.0}, materials::hedge);
    for (double y = y0 + 4.0; y < y1 - 2.0; y += rng.uniform(6.0, 10.0)) {
      add_circle(out, {xm + rng.uniform(-1.0, 1.0), y}, 0.25, materials::tree_trunk);
      add_circle(out, {xm, y}, 2.0, materials::canopy);
    }
  }
  add_circle(out, {xm, y0}, 0.15, materials::pole);
  add_circle(out, {xm, y1}, 0.15, materials::pole);
  if (rng.chance(0.1)) add_box(out, {xm, 0.5 * (y0 + y1)}, kPi / 2.0, 8.0, 2.5, materials::car);  // a van/kiosk
}

}  // namespace

void build_grid_world(World& world, Rng& rng, const WorldOptions& options) {
  const GridParams g = params_for(world.kind, rng);
  world.speed_limit = g.speed_limit;
  build_route(world, rng, g, options.route_length_m);
  const RouteClearance clear(world.route);
  const double reach = world.kind == WorldKind::Parking ? 120.0 : 200.0;
  for (const auto& [i, j] : blocks_near_route(world.route, g, reach)) {
    Rng block_rng(mix_seed(world.seed, static_cast<std::uint64_t>(i * 1000003 + j)));
    if (world.kind == WorldKind::Parking) {
      parking_block(world.primitives, block_rng, i, j, g, clear);
    } else {
      urban_block(world.primitives, block_rng, i, j, g, clear);
    }
  }
}

}  // namespace cfear::sim::detail
