// The conditions the accuracy suite needs, each checked on what the simulator really generates:
// braking/accelerating at >= 2 m/s^2 between speeds (not only at stops), stop-and-go
// standstills, 25 m/s and a flying start, dense traffic (along, crossing, alongside), the
// posts-only road, and rain (noise floor and clutter up, attenuation with range).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cfear/sim/scan_stats.hpp"
#include "cfear/sim/sequence.hpp"
#include "sim_test_helpers.hpp"

using namespace cfear::sim;
using namespace cfear::sim::test;

namespace {

// Runs of falling (or rising) speed, sampled every 0.1 s, that change it by more than 3 m/s.
struct SpeedChange {
  bool braking = false;
  double from = 0.0;        // m/s
  double to = 0.0;          // m/s
  double mean_accel = 0.0;  // |to - from| / duration, m/s^2
};

std::vector<SpeedChange> speed_changes(const Trajectory& t) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.samples().size(); i += 100) v.push_back(t.samples()[i].v);  // 1 ms samples
  std::vector<SpeedChange> out;
  const auto close = [&](std::size_t a, std::size_t b) {
    if (b > a && std::abs(v[b] - v[a]) > 3.0)
      out.push_back({v[b] < v[a], v[a], v[b], std::abs(v[b] - v[a]) / (0.1 * static_cast<double>(b - a))});
  };
  std::size_t start = 0;
  int dir = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const int d = v[i] > v[i - 1] ? 1 : (v[i] < v[i - 1] ? -1 : 0);
    if (d != 0 && d == dir) continue;
    close(start, i - 1);
    start = i - 1;
    dir = d;
  }
  close(start, v.size() - 1);
  return out;
}

// Durations (s) of every standstill except the one at the end of the route; a stop of under
// 0.1 s is the controller halting short of a stop line and creeping up to it, not counted.
std::vector<double> standstills(const Trajectory& t) {
  std::vector<double> out;
  const auto& s = t.samples();
  const double dt = static_cast<double>(t.dt_ns()) * 1e-9;
  double still = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].v == 0.0) {
      still += dt;
    } else if (still > 0.0) {
      if (still >= 0.1) out.push_back(still);
      still = 0.0;
    }
  }
  return out;
}

}  // namespace

TEST_CASE("speed changes brake and accelerate at >= 2 m/s^2 again and again between speeds") {
  WorldOptions o;
  o.route_length_m = 600.0;
  o.speed_changes = true;
  const World w = make_world(WorldKind::OpenRoad, 8, o);
  REQUIRE(w.speed_zones.size() >= 5);
  TrajectoryLimits lim;
  lim.max_accel = 3.0;
  lim.max_decel = 4.0;
  const Trajectory t = make_trajectory(w, lim, 0);
  std::size_t braking = 0;
  std::size_t accelerating = 0;
  for (const auto& c : speed_changes(t)) {
    if (c.from < 2.0 || c.to < 2.0) continue;  // from the start, to the end: not between speeds
    INFO((c.braking ? "braking " : "accelerating ") << c.from << " -> " << c.to << " m/s at " << c.mean_accel
                                                    << " m/s^2");
    CHECK(c.mean_accel >= 2.0);
    (c.braking ? braking : accelerating) += 1;
  }
  CHECK(braking >= 4);
  CHECK(accelerating >= 4);
  CHECK(standstills(t).empty());  // the open road has no stops
  SECTION("the default driver (1.5 m/s^2) accelerates more gently") {
    const World plain = make_world(WorldKind::OpenRoad, 8, {600.0});
    for (const auto& c : speed_changes(make_trajectory(plain, {}, 0)))
      if (!c.braking) CHECK(c.mean_accel < 1.5 + 1e-9);
  }
}

TEST_CASE("stop-and-go stands still for the asked seconds about every so many metres") {
  WorldOptions o;
  o.route_length_m = 600.0;
  o.stop_every_m = 80.0;
  o.stop_s = 5.0;
  const World w = make_world(WorldKind::Suburban, 4, o);
  TrajectoryLimits lim;
  lim.max_accel = 2.0;
  lim.max_decel = 3.0;
  const auto still = standstills(make_trajectory(w, lim, 0));
  INFO("standstills: " << still.size());
  CHECK(still.size() >= 5);  // ≈ 600 / 80, less the last 30 m and merged neighbours
  for (const double s : still) CHECK(s >= 1.9);  // the suburban world's own stops: 2-6 s
  CHECK(std::count_if(still.begin(), still.end(), [](double s) { return std::abs(s - 5.0) < 0.01; }) >= 4);
}

TEST_CASE("a 25 m/s highway and a flying start") {
  WorldOptions o;
  o.route_length_m = 1000.0;
  const World w = make_world(WorldKind::OpenRoad, 6, o);
  TrajectoryLimits lim;
  lim.max_speed = 25.0;
  lim.obey_world_speed_limit = false;
  lim.max_lateral_accel = 4.0;
  lim.start_speed = 25.0;
  const Trajectory t = make_trajectory(w, lim, 0);
  CHECK(t.samples().front().v == Approx(25.0));
  double vmax = 0.0;
  std::size_t fast = 0;
  for (const auto& s : t.samples()) {
    vmax = std::max(vmax, s.v);
    fast += s.v > 24.5 ? 1U : 0U;
  }
  CHECK(vmax <= 25.0 + 1e-9);
  CHECK(static_cast<double>(fast) > 0.6 * static_cast<double>(t.samples().size()));
  SECTION("the world's limit caps it unless ignored") {
    lim.obey_world_speed_limit = true;
    const Trajectory capped = make_trajectory(w, lim, 0);
    CHECK(capped.samples().front().v == Approx(w.speed_limit));
  }
}

TEST_CASE("dense traffic: vehicles along, across and alongside the route, all near the ego") {
  SequenceSpec spec;
  spec.world = WorldKind::Urban;
  spec.seed = 12;
  spec.length_m = 400.0;
  spec.moving_vehicles = 12;
  spec.crossing_vehicles = 6;
  spec.pacing_vehicles = 2;
  const Sequence seq(spec);
  const World& w = seq.world();
  REQUIRE(w.vehicles.size() == 20);
  const auto motion_count = [&](MovingVehicle::Motion m) {
    return std::count_if(w.vehicles.begin(), w.vehicles.end(), [&](const MovingVehicle& v) { return v.motion == m; });
  };
  CHECK(motion_count(MovingVehicle::Motion::Along) == 12);
  CHECK(motion_count(MovingVehicle::Motion::Crossing) == 6);
  CHECK(motion_count(MovingVehicle::Motion::Pacing) == 2);
  for (const auto& v : w.vehicles) {
    if (v.motion != MovingVehicle::Motion::Crossing) continue;
    CHECK(distance_to_route(w, v.centre) < 8.0);  // on a cross street, inside an intersection of the route
  }
  double near_sum = 0.0;
  std::size_t crossing_near = 0;
  for (std::size_t k = 0; k < seq.scan_count(); ++k) {
    const auto gt = seq.ground_truth(k);
    const double t_s = static_cast<double>(gt.stamp_ns - seq.trajectory().start_ns()) * 1e-9;
    const double ego_s = seq.trajectory().sample_at(gt.stamp_ns).s;
    std::size_t near = 0;
    for (const auto& v : w.vehicles) {
      const Pose p = w.vehicle_pose(v, t_s, ego_s);
      const double d = std::hypot(p.x - gt.pose.x, p.y - gt.pose.y);
      near += d < 50.0 ? 1U : 0U;
      if (v.motion == MovingVehicle::Motion::Pacing) CHECK(d < 21.0);
      if (v.motion == MovingVehicle::Motion::Crossing && d < 30.0) ++crossing_near;
    }
    near_sum += static_cast<double>(near);
  }
  const double mean_near = near_sum / static_cast<double>(seq.scan_count());
  INFO("vehicles within 50 m on average: " << mean_near << "; crossing ones within 30 m: " << crossing_near << " scans");
  CHECK(mean_near >= 4.0);
  CHECK(crossing_near >= 10);
}

TEST_CASE("a pacing vehicle stays where it is relative to the ego; one that would hold the sensor is not drawn") {
  World w = empty_world();
  MovingVehicle alongside;
  alongside.motion = MovingVehicle::Motion::Pacing;
  alongside.s0 = 12.0;
  alongside.lateral = 3.5;
  w.vehicles.push_back(alongside);
  const Trajectory drive = constant_speed(w, 10.0, 20.0);
  ScanRenderer renderer(w, clean_sensor(), 3);
  cfear::datasets::OwnedScan early;
  cfear::datasets::OwnedScan late;
  renderer.render(drive, kStart, early);
  renderer.render(drive, kStart + 10'000'000'000, late);  // 100 m further on
  const auto strongest = [](const cfear::datasets::OwnedScan& s) {
    return static_cast<std::size_t>(std::max_element(s.bins8.begin(), s.bins8.end()) - s.bins8.begin());
  };
  REQUIRE(early.bins8[strongest(early)] > 60);
  const auto a = strongest(early);
  const auto b = strongest(late);
  CHECK(std::abs(static_cast<long>(a / early.bins) - static_cast<long>(b / late.bins)) <= 2);  // row
  CHECK(std::abs(static_cast<long>(a % early.bins) - static_cast<long>(b % late.bins)) <= 3);  // bin

  w.vehicles.front().s0 = 0.0;  // on top of the sensor
  w.vehicles.front().lateral = 0.0;
  ScanRenderer inside(w, clean_sensor(), 3);
  cfear::datasets::OwnedScan none;
  inside.render(drive, kStart, none);
  CHECK(*std::max_element(none.bins8.begin(), none.bins8.end()) == 0);
}

TEST_CASE("the posts world has delineator posts every 50 m on both sides and nothing else") {
  WorldOptions o;
  o.route_length_m = 800.0;
  const World w = make_world(WorldKind::Posts, 5, o);
  const double len = w.route.length();
  CHECK(static_cast<double>(w.primitives.size()) == Approx(2.0 * len / 50.0).epsilon(0.1));
  for (const Primitive& p : w.primitives) {
    CHECK(p.shape == Primitive::Shape::Circle);
    CHECK(p.radius == 0.06);
    CHECK(p.material.reflectivity == materials::reflector_post.reflectivity);
    CHECK(distance_to_route(w, p.a) == Approx(6.0).margin(0.4));
  }
  CHECK(std::strcmp(to_string(WorldKind::Posts), "posts") == 0);
}

TEST_CASE("rain raises the noise floor and the near clutter and attenuates with range") {
  SequenceSpec dry;
  dry.world = WorldKind::Suburban;
  dry.seed = 3;
  dry.duration_s = 2.0;
  SequenceSpec wet = dry;
  wet.rain_mm_per_h = 16.0;
  const auto stats = [](const SequenceSpec& spec) {
    const Sequence seq(spec);
    ScanRenderer renderer(seq.world(), seq.sensor(), seq.noise_seed());
    cfear::datasets::OwnedScan scan;
    renderer.render(seq.trajectory(), seq.scan_start_ns(2), scan);
    return compute_stats({scan.azimuths, scan.bins, scan.bins8});
  };
  const IntensityStats d = stats(dry);
  const IntensityStats r = stats(wet);
  INFO("far-range median " << d.far_median << " -> " << r.far_median << ", band 1 mean " << d.band_mean[0] << " -> "
                           << r.band_mean[0]);
  CHECK(r.far_median >= d.far_median + 3.0);   // noise × 1.8: +5 units
  CHECK(r.band_mean[0] >= d.band_mean[0] + 4.0);  // rain clutter close by

  SECTION("a pole at 150 m loses the two-way attenuation, 1.8·R^0.75 dB/km") {
    World w = empty_world();
    add_circle(w.primitives, {150.05, 0.0}, 0.05, materials::pole);
    const Trajectory still = constant_speed(w, 0.0, 1.0);
    SensorModel clear = clean_sensor();
    SensorModel rain = clear;
    apply_rain(rain, 16.0);
    rain.volume_clutter_at_10m = 0.0;  // the return alone
    const auto peak = [&](const SensorModel& s) {
      ScanRenderer renderer(w, s, 1);
      cfear::datasets::OwnedScan scan;
      renderer.render(still, kStart, scan);
      return static_cast<double>(*std::max_element(scan.bins8.begin(), scan.bins8.end()));
    };
    const double expected_units = 1.8 * std::pow(16.0, 0.75) * 0.150 * 8.5 * std::log(10.0) / 10.0;  // 4.2
    CHECK(peak(clear) - peak(rain) == Approx(expected_units).margin(1.0));
  }
  SECTION("no rain changes nothing") {
    SensorModel s = *sensor_preset("cts350x");
    const double noise = s.noise_mean;
    apply_rain(s, 0.0);
    CHECK(s.noise_mean == noise);
    CHECK(s.attenuation_db_per_km == 0.0);
    CHECK(s.volume_clutter_at_10m == 0.0);
  }
}
