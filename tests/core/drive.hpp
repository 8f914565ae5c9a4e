#pragma once
// Runs the estimator over a synthetic drive and compares it with the true trajectory.
#include <cmath>
#include <vector>

#include "cfear/odometry.hpp"
#include "synthetic_world.hpp"

namespace cfear::test {

struct DriveReport {
  std::vector<SE2> truth;     // relative to the first scan's reference pose
  std::vector<SE2> estimate;
  std::vector<Result> results;
  double path_length = 0.0;
  double final_translation_error = 0.0;  // m
  double final_yaw_error_deg = 0.0;
  double max_translation_error = 0.0;
};

inline DriveReport run_drive(const Config& config, const synth::Trajectory& traj, const synth::World& world,
                             const synth::ScanSpec& spec, std::uint32_t scans, std::uint64_t seed = 7) {
  Odometry odo(config);
  synth::Rng rng(seed);
  synth::ScanBuffer buf;
  DriveReport rep;
  SE2 first;
  const double dt_az = spec.period_s / spec.azimuths;
  for (std::uint32_t i = 0; i < scans; ++i) {
    const double t0 = i * spec.period_s;
    const auto stamp0 = static_cast<std::int64_t>(std::llround(t0 * 1e9)) + 1'000'000'000'000LL;
    synth::render(world, traj, t0, stamp0, spec, rng, buf);
    const Result& r = odo.process(buf.view());
    // Reference time: midpoint of the first and last azimuth stamps.
    const double t_ref = t0 + 0.5 * dt_az * (spec.azimuths - 1);
    const SE2 g = traj.pose(t_ref);
    if (i == 0) first = g;
    const SE2 rel = first.inverse() * g;
    if (!rep.truth.empty()) rep.path_length += (rel.t() - rep.truth.back().t()).norm();
    rep.truth.push_back(rel);
    rep.estimate.push_back(SE2::from(r.pose));
    rep.results.push_back(r);
    const double e = (rep.truth.back().t() - rep.estimate.back().t()).norm();
    rep.max_translation_error = std::max(rep.max_translation_error, e);
  }
  rep.final_translation_error = (rep.truth.back().t() - rep.estimate.back().t()).norm();
  rep.final_yaw_error_deg = std::abs(wrap_angle(rep.truth.back().yaw - rep.estimate.back().yaw)) * 180.0 / 3.141592653589793;
  return rep;
}

}  // namespace cfear::test
