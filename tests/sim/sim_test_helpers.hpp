#pragma once
// Small worlds and trajectories for the simulator's tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cfear/sim/renderer.hpp"
#include "cfear/sim/sensor_model.hpp"
#include "cfear/sim/trajectory.hpp"
#include "cfear/sim/world.hpp"

#include <unistd.h>

namespace cfear::sim::test {

constexpr std::int64_t kStart = 1'600'000'000'000'000'000;

// A sensor with every random or clutter term switched off, so a target's peak is exact.
inline SensorModel clean_sensor(const char* name = "cir204") {
  SensorModel s = *sensor_preset(name);
  s.noise_mean = 0.0;
  s.clutter_peak = 0.0;
  s.speckle_depth = 0.0;
  s.leakage_units.clear();
  s.near_loss_units = 0.0;
  return s;
}

// An empty world whose route runs 500 m along +x from the origin.
inline World empty_world() {
  World w;
  w.route.straight(500.0);
  return w;
}

// Constant speed `v` along the route for `seconds` (v = 0: standing at the origin).
inline Trajectory constant_speed(const World& w, double v, double seconds) {
  std::vector<TrajectorySample> samples;
  const std::int64_t dt = 1'000'000;
  for (std::int64_t k = 0; k * dt <= static_cast<std::int64_t>(seconds * 1e9); ++k) {
    samples.push_back({v * static_cast<double>(k) * 1e-3, v, 0.0, 0.0});
  }
  return Trajectory(w.route, std::move(samples), kStart, dt);
}

// A fresh, empty folder under the temp dir for this process.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("cfear-sim-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Distance from `p` to the nearest point of the world's route (sampled every 0.25 m).
inline double distance_to_route(const World& w, Vec2 p) {
  double best = 1e9;
  for (double s = 0.0; s <= w.route.length(); s += 0.25) {
    const PathPoint q = w.route.at(s);
    best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
  }
  return best;
}

}  // namespace cfear::sim::test
