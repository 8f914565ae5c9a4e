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

enum class WorldKind : std::uint8_t { Urban, Suburban, OpenRoad, Tunnel, Parking };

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

// A vehicle driving along the route at constant speed; `lateral` > 0 is left of the route.
struct MovingVehicle {
  double s0 = 0.0;       // arc length at t = 0 (sequence start)
  double speed = 10.0;   // m/s along its direction
  double lateral = 3.5;  // m
  bool oncoming = false; // drives against the route direction
  double length = 4.6;
  double width = 1.9;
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
  double speed_limit = 15.0;          // m/s the world's roads allow
  std::vector<Primitive> primitives;  // static scene
  std::vector<MovingVehicle> vehicles;

  // Pose (centre, heading) of a moving vehicle `t_s` seconds after the sequence start.
  Pose vehicle_pose(const MovingVehicle& v, double t_s) const noexcept;
};

struct WorldOptions {
  double route_length_m = 2000.0;       // the route is at least this long
  std::uint32_t moving_vehicles = 0;
};

World make_world(WorldKind kind, std::uint64_t seed, const WorldOptions& options = {});

// Helpers shared by the generators (world_common.cpp).
void add_box(std::vector<Primitive>& out, Vec2 centre, double heading, double length, double width,
             const Material& material);
void add_segment(std::vector<Primitive>& out, Vec2 a, Vec2 b, const Material& material);
void add_circle(std::vector<Primitive>& out, Vec2 c, double radius, const Material& material);

}  // namespace cfear::sim
