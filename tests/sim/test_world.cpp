#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "cfear/sim/world.hpp"
#include "cfear/sim/world_index.hpp"
#include "sim_test_helpers.hpp"

using namespace cfear::sim;
using cfear::sim::test::distance_to_route;

TEST_CASE("worlds are deterministic and non-empty and keep the road clear") {
  for (const auto kind : {WorldKind::Urban, WorldKind::Suburban, WorldKind::OpenRoad, WorldKind::Tunnel,
                          WorldKind::Parking, WorldKind::Posts}) {
    WorldOptions o;
    o.route_length_m = 600.0;
    const World a = make_world(kind, 9, o);
    const World b = make_world(kind, 9, o);
    const World c = make_world(kind, 10, o);
    INFO(to_string(kind));
    REQUIRE(a.primitives.size() > 20);
    REQUIRE(a.primitives.size() == b.primitives.size());
    bool same = true;
    for (std::size_t i = 0; i < a.primitives.size(); ++i) {
      const Primitive& p = a.primitives[i];
      const Primitive& q = b.primitives[i];
      same = same && p.a.x == q.a.x && p.a.y == q.a.y && p.b.x == q.b.x && p.b.y == q.b.y && p.radius == q.radius &&
             p.material.reflectivity == q.material.reflectivity;
    }
    CHECK(same);
    CHECK(a.route.length() >= 600.0);
    CHECK((c.primitives.size() != a.primitives.size() || c.primitives[5].a.x != a.primitives[5].a.x));
    // Nothing within 1.8 m of the route centre line (sampled: every 7th primitive).
    for (std::size_t i = 0; i < a.primitives.size(); i += 7) {
      const Primitive& p = a.primitives[i];
      const Vec2 mid = p.shape == Primitive::Shape::Circle ? p.a : 0.5 * (p.a + p.b);
      CHECK(distance_to_route(a, mid) > 1.8 + p.radius);
    }
  }
}

TEST_CASE("world kinds parse by name") {
  CHECK(parse_world_kind("open-road") == WorldKind::OpenRoad);
  CHECK(std::strcmp(to_string(WorldKind::Tunnel), "tunnel") == 0);
  CHECK_FALSE(parse_world_kind("moon").has_value());
}

TEST_CASE("the tunnel is nearly degenerate: parallel walls, sparse niches and fixtures") {
  WorldOptions o;
  o.route_length_m = 800.0;
  const World w = make_world(WorldKind::Tunnel, 4, o);
  double wall_m = 0.0, other_m = 0.0;
  std::size_t side_faces = 0, fixtures = 0;
  for (const Primitive& p : w.primitives) {
    if (p.shape == Primitive::Shape::Circle) {  // a cabinet or sign on the wall
      CHECK(distance_to_route(w, p.a) == Approx(5.25).margin(0.05));
      ++fixtures;
      continue;
    }
    const Vec2 mid = 0.5 * (p.a + p.b);
    const double d = distance_to_route(w, mid);
    const double len = std::hypot(p.b.x - p.a.x, p.b.y - p.a.y);
    if (d == Approx(5.5).margin(0.05)) {
      wall_m += len;  // the wall, parallel to the track
    } else if (d == Approx(6.7).margin(0.05)) {
      other_m += len;  // a niche's back wall (also parallel, 1.2 m further out)
    } else {
      CHECK(d == Approx(6.1).margin(0.05));  // a niche's side face, across the track
      CHECK(len == Approx(1.2).margin(0.05));
      other_m += len;
      ++side_faces;
    }
  }
  const double length = w.route.length();
  // Niches about every 150 m on each side, fixtures about every 60 m: along the track the scene
  // says almost nothing, which is what the world is for.
  const double niches = static_cast<double>(side_faces) / 2.0;
  CHECK(niches >= 2.0 * length / 170.0 - 2.0);
  CHECK(niches <= 2.0 * length / 130.0 + 2.0);
  CHECK(static_cast<double>(fixtures) >= 2.0 * length / 75.0 - 2.0);
  CHECK(static_cast<double>(fixtures) <= 2.0 * length / 50.0 + 2.0);
  CHECK(wall_m > 0.95 * (wall_m + other_m));
  CHECK(wall_m > 1.9 * length * 0.95);  // both walls, nearly all the way
}

TEST_CASE("the ray index finds the nearest opaque surface and what lies before it") {
  std::vector<Primitive> prims;
  add_segment(prims, {10.0, -5.0}, {10.0, 5.0}, materials::building);  // opaque at 10 m
  add_circle(prims, {5.0, 0.0}, 1.0, materials::canopy);                // transmissive, 4 m
  add_segment(prims, {20.0, -5.0}, {20.0, 5.0}, materials::building);  // hidden
  add_circle(prims, {0.0, 30.0}, 0.5, materials::pole);                 // off the ray
  const WorldIndex index(prims, 4.0);
  RayScratch scratch = index.make_scratch();
  index.cast({0.0, 0.0}, {1.0, 0.0}, 100.0, 0.0, scratch);
  REQUIRE(scratch.hits.size() == 2);
  CHECK(scratch.hits[0].t == Approx(4.0));
  CHECK(scratch.hits[1].t == Approx(10.0));
  CHECK(scratch.hits[1].cos_incidence == Approx(1.0));
  index.cast({0.0, 0.0}, {0.0, 1.0}, 100.0, 0.0, scratch);
  REQUIRE(scratch.hits.size() == 1);
  CHECK(scratch.hits[0].t == Approx(29.5));
  index.cast({0.0, 0.0}, {0.0, 1.0}, 20.0, 0.0, scratch);  // beyond max range
  CHECK(scratch.hits.empty());
  index.cast({0.0, 0.0}, {-1.0, 0.0}, 100.0, 0.0, scratch);
  CHECK(scratch.hits.empty());
}

TEST_CASE("thin objects are widened to the sub-ray's wedge with their return scaled down") {
  std::vector<Primitive> prims;
  add_circle(prims, {100.0, 0.15}, 0.05, materials::pole);  // 0.09 deg beside the ray at 100 m
  const WorldIndex index(prims);
  RayScratch scratch = index.make_scratch();
  index.cast({0.0, 0.0}, {1.0, 0.0}, 200.0, 0.0, scratch);  // a true ray misses it
  CHECK(scratch.hits.empty());
  const double half = std::tan(deg2rad(0.125));  // a 0.25 deg wedge: 0.22 m half width at 100 m
  index.cast({0.0, 0.0}, {1.0, 0.0}, 200.0, half, scratch);
  REQUIRE(scratch.hits.size() == 1);
  CHECK(scratch.hits[0].coverage == Approx(0.05 / (100.0 * half)).epsilon(0.01));
  CHECK(scratch.hits[0].transmission == Approx(1.0 - scratch.hits[0].coverage));
  index.cast({0.0, 0.0}, unit(deg2rad(0.3)), 200.0, half, scratch);  // the next sub-ray: no double count
  CHECK(scratch.hits.empty());
}
