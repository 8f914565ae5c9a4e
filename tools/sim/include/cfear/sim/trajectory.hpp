#pragma once
// The ego vehicle's motion along a world's route: a speed profile that respects speed, yaw
// rate, lateral and longitudinal acceleration limits, the world's stops and speed zones,
// integrated in time. pose_at() is the single source of truth for both the renderer (per azimuth) and the
// ground truth (per scan), so the two cannot disagree.
#include <cstdint>
#include <vector>

#include "cfear/sim/geometry.hpp"
#include "cfear/sim/world.hpp"

namespace cfear::sim {

struct TrajectoryLimits {
  double max_speed = 15.0;                  // m/s (also capped by the world's speed limit)
  double max_accel = 1.5;                   // m/s^2
  double max_decel = 2.5;                   // m/s^2 (positive number)
  double max_yaw_rate = deg2rad(40.0);      // rad/s
  double max_lateral_accel = 3.0;           // m/s^2
  bool obey_world_speed_limit = true;
  double start_speed = 0.0;                 // m/s at t = 0 (capped by what the route allows there)
};

struct TrajectorySample {
  double s = 0.0;         // arc length along the route
  double v = 0.0;         // m/s
  double accel = 0.0;     // m/s^2
  double yaw_rate = 0.0;  // rad/s
};

class Trajectory {
 public:
  // Samples every `dt_ns` from start_ns; `route` must outlive the trajectory.
  Trajectory(const Path& route, std::vector<TrajectorySample> samples, std::int64_t start_ns,
             std::int64_t dt_ns);

  Pose pose_at(std::int64_t t_ns) const noexcept;      // interpolated, clamped to the ends
  TrajectorySample sample_at(std::int64_t t_ns) const noexcept;
  std::int64_t start_ns() const noexcept { return start_ns_; }
  std::int64_t end_ns() const noexcept;
  std::int64_t dt_ns() const noexcept { return dt_ns_; }
  double length_m() const noexcept;                    // distance driven
  const std::vector<TrajectorySample>& samples() const noexcept { return samples_; }

 private:
  const Path* route_;
  std::vector<TrajectorySample> samples_;
  std::int64_t start_ns_;
  std::int64_t dt_ns_;
};

// Drives the whole route (or until `max_duration_s`, if > 0).
Trajectory make_trajectory(const World& world, const TrajectoryLimits& limits, std::int64_t start_ns,
                           double max_duration_s = 0.0, std::int64_t dt_ns = 1'000'000);

}  // namespace cfear::sim
