#pragma once
// Procedural 2-D worlds for the radar simulator: line segments and circles with a radar
// material, a drivable route through them, where the ego vehicle stops, and optional moving
// vehicles. Everything is a pure function of (kind, seed, options).
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "cfear/sim/geometry.hpp"
#include "cfear/sim/path.hpp"

namespace cfear::sim {

enum class WorldKind : std::uint8_t { Urban, Suburban, OpenRoad, Tunnel, Parking, Posts };

std::optional<WorldKind> parse_world_kind(std::string_view name) noexcept;
const char* to_string(WorldKind kind) noexcept;  // "urban", "suburban", "open-road", …

// How a surface returns radar energy.
struct Material {
  float reflectivity = 100.0F;  // peak intensity (8-bit units) at 10 m, normal incidence
  float transmission = 0.0F;    // fraction of the power passing through (0: opaque)
  float specularity = 0.3F;     // 0 rough .. 1 mirror: incidence fall-off and multipath ghosts
};

namespace materials {
constexpr Material building{112.0F, 0.0F, 0.45F};
constexpr Material concrete_wall{104.0F, 0.0F, 0.6F};
constexpr Material car{118.0F, 0.3F, 0.7F};  // the radar (on a roof) partly sees over cars
constexpr Material pole{128.0F, 0.0F, 0.2F};
constexpr Material sign{132.0F, 0.0F, 0.9F};
constexpr Material reflector_post{118.0F, 0.0F, 0.1F};
constexpr Material guard_rail{110.0F, 0.0F, 0.8F};
constexpr Material tree_trunk{108.0F, 0.0F, 0.1F};
constexpr Material canopy{82.0F, 0.55F, 0.0F};
constexpr Material hedge{88.0F, 0.35F, 0.0F};
constexpr Material fence{84.0F, 0.6F, 0.3F};
}  // namespace materials

struct Primitive {
  enum class Shape : std::uint8_t { Segment, Circle };
  Shape shape = Shape::Segment;
  Vec2 a;              // segment start, or circle centre
  Vec2 b;              // segment end (unused for circles)
  double radius = 0.0; // circles only
  Material material;
};

// Another vehicle at constant speed. Along: on the route, `lateral` > 0 left of it, with or
// against the route direction. Crossing: on a straight street across the route through `centre`
// (heading `heading`), from -span to +span and again. Pacing: alongside the ego vehicle,
// `s0` metres ahead of it on the route (negative: behind), at its speed.
struct MovingVehicle {
  enum class Motion : std::uint8_t { Along, Crossing, Pacing };
  Motion motion = Motion::Along;
  double s0 = 0.0;       // Along: arc length at t = 0; Crossing: position on its street at t = 0;
                         // Pacing: arc length ahead of the ego
  double speed = 10.0;   // m/s along its direction (Pacing: the ego's)
  double lateral = 3.5;  // m, left of its direction of travel's reference line
  bool oncoming = false; // Along: drives against the route direction
  Vec2 centre;           // Crossing: where its street crosses the route
  double heading = 0.0;  // Crossing: direction of travel
  double span = 60.0;    // Crossing: half length of its stretch of street
  double length = 4.6;
  double width = 1.9;
};

// Where a street crosses the route (grid worlds: every intersection the route passes).
struct Crossing {
  Vec2 centre;
  double heading = 0.0;  // of the crossing street
};

// The ego driver's cruise speed from `s` on, as a fraction of its top speed.
struct SpeedZone {
  double s = 0.0;
  double fraction = 1.0;
};

// Where the ego vehicle stops, and for how long.
struct Stop {
  double s = 0.0;         // arc length along the route
  double duration_s = 0.0;
};

struct World {
  WorldKind kind = WorldKind::Urban;
  std::uint64_t seed = 0;
  Path route;
  std::vector<Stop> stops;            // increasing s
  std::vector<SpeedZone> speed_zones; // increasing s; none: cruise at the top speed
  double speed_limit = 15.0;          // m/s the world's roads allow
  std::vector<Primitive> primitives;  // static scene
  std::vector<Crossing> crossings;    // grid worlds' intersections on the route
  std::vector<MovingVehicle> vehicles;

  // Pose (centre, heading) of a moving vehicle `t_s` seconds after the sequence start, when the
  // ego vehicle is at arc length `ego_s` (used by pacing vehicles only).
  Pose vehicle_pose(const MovingVehicle& v, double t_s, double ego_s) const noexcept;
};

struct WorldOptions {
  double route_length_m = 2000.0;       // the route is at least this long
  std::uint32_t moving_vehicles = 0;    // along the route, half oncoming
  std::uint32_t crossing_vehicles = 0;  // across the route (at intersections in grid worlds)
  std::uint32_t pacing_vehicles = 0;    // alongside the ego vehicle at its speed
  double stop_every_m = 0.0;            // > 0: also stop about this often (stop-and-go) …
  double stop_s = 5.0;                  //   … for this long
  bool speed_changes = false;           // cruise speed alternates between slow and full
};

World make_world(WorldKind kind, std::uint64_t seed, const WorldOptions& options = {});

// Helpers shared by the generators (world_common.cpp).
void add_box(std::vector<Primitive>& out, Vec2 centre, double heading, double length, double width,
             const Material& material);
void add_segment(std::vector<Primitive>& out, Vec2 a, Vec2 b, const Material& material);
void add_circle(std::vector<Primitive>& out, Vec2 c, double radius, const Material& material);

}  // namespace cfear::sim
