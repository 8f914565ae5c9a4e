#pragma once
// A uniform grid over the static primitives, walked cell by cell along a ray (Amanatides &
// Woo), so a ray tests only the handful of primitives near its path.
#include <cstdint>
#include <vector>

#include "cfear/sim/world.hpp"

namespace cfear::sim {

struct RayHit {
  double t = 0.0;               // distance along the ray
  double cos_incidence = 1.0;   // |cos| of the angle between ray and surface normal
  Vec2 normal;                  // unit, facing the ray origin
  const Material* material = nullptr;
  double coverage = 1.0;        // fraction of the sub-ray's wedge the surface fills
  double transmission = 0.0;    // of the wedge: material transmission where covered, 1 elsewhere
  Vec2 centre;                  // widened hits (coverage < 1): where the object really is
};

// Per-caller scratch (so one index can serve several renderers).
struct RayScratch {
  std::vector<std::uint32_t> mailbox;  // last ray that tested each primitive
  std::uint32_t ray_id = 0;
  std::vector<RayHit> hits;
};

// A sub-ray stands for a wedge of half-angle atan(half_width): objects narrower than the wedge
// are widened to fill it and their return scaled by the fraction they really cover, so small
// poles are never missed between sub-rays (and never counted twice).
bool intersect(const Primitive& p, Vec2 origin, Vec2 dir, double half_width, RayHit& hit) noexcept;

// How far a primitive can be widened (the index registers every primitive this much larger).
constexpr double kMaxWidening = 1.2;
// A ray ends where less than this fraction of its power is left (an opaque surface: 0).
constexpr double kMinTransmission = 1e-3;

class WorldIndex {
 public:
  explicit WorldIndex(const std::vector<Primitive>& primitives, double cell_m = 8.0);

  // Fills scratch.hits with the surfaces the ray meets, nearest first, ending with the first
  // opaque one, or the one after which less than kMinTransmission of the power is left, or
  // at max_range. `dir` must be a unit vector.
  void cast(Vec2 origin, Vec2 dir, double max_range, double half_width, RayScratch& scratch) const;
  RayScratch make_scratch() const { return RayScratch{std::vector<std::uint32_t>(prims_->size(), 0U), 0U, {}}; }

 private:
  const std::vector<Primitive>* prims_;
  double cell_;
  Vec2 lo_;
  std::int64_t nx_ = 0;
  std::int64_t ny_ = 0;
  std::vector<std::uint32_t> start_;  // CSR: cell -> [start_[c], start_[c+1]) in items_
  std::vector<std::uint32_t> items_;
};

}  // namespace cfear::sim
