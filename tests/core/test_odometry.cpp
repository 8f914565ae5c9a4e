// The whole estimator over synthetic drives: polar scans rendered from a 2-D world of walls
// and poles with per-azimuth timestamps and motion during the sweep.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "drive.hpp"

using namespace cfear;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

synth::ScanSpec test_spec() {
  synth::ScanSpec spec;
  spec.bins = 2000;  // 87.6 m of 0.0438 m bins: keeps the test fast in sanitizer builds
  return spec;
}

std::size_t not_tracking(const test::DriveReport& rep) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < rep.results.size(); ++i) {
    n += rep.results[i].status != Status::Ok && rep.results[i].status != Status::Degraded;
  }
  return n;
}

// Two straight walls 11 m apart; poles only over the first 30 m (1.5 m in front of the walls),
// so once they are out of range (87.6 m here) nothing constrains the along-track motion.
synth::World featureless_corridor() {
  synth::World corridor;
  corridor.segments.push_back({Eigen::Vector2d(-100.0, 5.5), Eigen::Vector2d(400.0, 5.5), 90.0});
  corridor.segments.push_back({Eigen::Vector2d(-100.0, -5.5), Eigen::Vector2d(400.0, -5.5), 90.0});
  for (double x = 2.0; x <= 30.0; x += 7.0) {
    corridor.poles.push_back({Eigen::Vector2d(x, 4.0), 0.2, 90.0});
    corridor.poles.push_back({Eigen::Vector2d(x + 3.5, -4.0), 0.2, 90.0});
  }
  return corridor;
}

}  // namespace

TEST_CASE("odometry tracks a drive with turns", "[odometry]") {
  const synth::Trajectory traj(synth::Trajectory::ramped(
      {{2.0, 10.0, 0.0}, {3.0, 10.0, 20.0 * kDeg}, {5.0, 10.0, 0.0}, {4.0, 10.0, -0.3}, {6.0, 10.0, 0.05}}, 0.5));
  const auto world = synth::world_along(traj, 3);
  const auto rep = test::run_drive(Config{}, traj, world, test_spec(), 80);
  // The scans carry the FMCW Doppler shift (a target ahead reads 0.48 m near at 10 m/s); the
  // same estimator without its correction is thrown off by it.
  Config uncorrected;
  uncorrected.sensor.doppler_s = 0.0;
  const auto off = test::run_drive(uncorrected, traj, world, test_spec(), 80);
  INFO("path " << rep.path_length << " m, final error " << rep.final_translation_error << " m, yaw "
               << rep.final_yaw_error_deg << " deg; without the Doppler correction "
               << off.final_translation_error << " m, " << off.final_yaw_error_deg << " deg");
  CHECK(off.final_translation_error > 3.0 * rep.final_translation_error);
  CHECK(off.final_yaw_error_deg > 3.0 * rep.final_yaw_error_deg);
  CHECK(rep.results[0].status == Status::Initialising);
  CHECK(not_tracking(rep) == 0);
  CHECK(rep.path_length > 190.0);
  CHECK(rep.final_translation_error < 0.01 * rep.path_length);
  CHECK(rep.final_yaw_error_deg < 0.5);
  // Body-frame velocity: forward ~10 m/s, no sideways speed.
  const Result& last = rep.results.back();
  CHECK(last.velocity.vx == Approx(10.0).margin(0.5));
  CHECK(std::abs(last.velocity.vy) < 0.5);
  CHECK(last.velocity.yaw_rate == Approx(0.05).margin(0.05));
  CHECK(last.point_count > 0);
  CHECK(last.surface_point_count > 0);
  CHECK(last.quality.correspondences >= 10);
  CHECK(last.covariance[0] > 0.0);
  CHECK(last.covariance[4] > 0.0);
  CHECK(last.covariance[8] > 0.0);
}

TEST_CASE("odometry stays put at standstill and makes no keyframes", "[odometry]") {
  const synth::Trajectory street({{12.0, 10.0, 0.02}}, SE2{-60.0, 0.0, 0.0});
  const auto world = synth::world_along(street, 5);
  const synth::Trajectory still({{30.0, 0.0, 0.0}});
  const auto rep = test::run_drive(*preset("cfear-1"), still, world, test_spec(), 30);
  CHECK(not_tracking(rep) == 0);
  // Speckle and clutter differ between scans: a few cm of jitter, but no drift, because the
  // keyframe stays the same.
  CHECK(rep.max_translation_error < 0.15);
  CHECK(rep.final_translation_error < 0.1);
  CHECK(rep.final_yaw_error_deg < 0.1);
  for (std::size_t i = 1; i < rep.results.size(); ++i) CHECK_FALSE(rep.results[i].new_keyframe);
  CHECK(std::abs(rep.results.back().velocity.vx) < 0.1);
}

TEST_CASE("odometry follows a 40 deg/s turn and 20 m/s", "[odometry]") {
  // Speed and yaw rate change within 1 s (about 1.2 g at most), as a vehicle can.
  const synth::Trajectory traj(synth::Trajectory::ramped(
      {{2.0, 20.0, 0.0}, {2.0, 8.0, 40.0 * kDeg}, {3.0, 20.0, 0.0}, {2.0, 8.0, -40.0 * kDeg}, {3.0, 20.0, 0.0}}, 1.0));
  const auto world = synth::world_along(traj, 9);
  // A sensor without the Doppler shift, which the published preset does not correct.
  synth::ScanSpec spec = test_spec();
  spec.doppler_s = 0.0;
  const auto rep = test::run_drive(*preset("cfear-1"), traj, world, spec, 48);
  INFO("path " << rep.path_length << " m, final error " << rep.final_translation_error << " m, yaw "
               << rep.final_yaw_error_deg << " deg");
  CHECK(not_tracking(rep) == 0);
  CHECK(rep.final_translation_error < 0.02 * rep.path_length);
  CHECK(rep.final_yaw_error_deg < 1.0);
}

TEST_CASE("odometry reset keeps the pose continuous and re-initialises", "[odometry]") {
  const synth::Trajectory traj({{10.0, 8.0, 0.0}});
  const auto world = synth::world_along(traj, 4);
  Odometry odo(*preset("cfear-2"));
  synth::Rng rng(1);
  synth::ScanBuffer buf;
  const synth::ScanSpec spec = test_spec();
  Pose2 before;
  for (int i = 0; i < 12; ++i) {
    synth::render(world, traj, 0.25 * i, 1'000'000'000 + 250'000'000LL * i, spec, rng, buf);
    const Result& r = odo.process(buf.view());
    if (i == 5) {
      before = r.pose;
      odo.reset();
    }
    if (i == 6) {
      CHECK(r.status == Status::Initialising);
      CHECK(r.new_keyframe);
      CHECK(r.pose.x == Approx(before.x));  // no velocity after reset: the pose stays
    }
    if (i > 6) CHECK((r.status == Status::Ok || r.status == Status::Degraded));
  }
}

TEST_CASE("down a featureless corridor the motion prior dead-reckons along the track", "[odometry]") {
  // 10 m/s, straight, 20 s.
  const synth::World corridor = featureless_corridor();
  const synth::Trajectory traj({{20.0, 10.0, 0.0}});
  // A drive that is already moving at its first scan, on a sensor without the Doppler shift
  // (the estimator told so) and on one with it: what this guards. Starting from rest, the
  // estimate still stands still here (open; the test after this one guards that it says so).
  synth::ScanSpec spec = test_spec();
  spec.doppler_s = 0.0;
  const auto drive = [&](const Config& config) { return test::run_drive(config, traj, corridor, spec, 80); };
  // Tracked all the way, along-track and cross-track within 2 % of the path. Cross-track
  // position and heading come from the walls, but as increments: the heading drifts (~0.9 deg
  // here, from the wall returns smeared at grazing incidence) and the cross-track error
  // follows it. Bounded, not small: see docs/accuracy.md.
  const auto check_holds_track = [](const test::DriveReport& r) {
    CHECK(not_tracking(r) == 0);
    CHECK(std::abs(r.estimate.back().x - r.truth.back().x) < 0.02 * r.path_length);
    CHECK(std::abs(r.estimate.back().y - r.truth.back().y) < 0.02 * r.path_length);
    CHECK(r.final_yaw_error_deg < 1.5);
  };
  Config with = *preset("cfeard");
  with.sensor.doppler_s = 0.0;
  Config without = with;  // the published estimators' behaviour
  without.registration.prior_weight = 0.0;
  without.registration.lock_information = 0.0;
  const auto a = drive(with);
  const auto b = drive(without);
  const double e_with = std::abs(a.estimate.back().x - a.truth.back().x);
  const double e_without = std::abs(b.estimate.back().x - b.truth.back().x);
  INFO("along-track error after " << a.path_length << " m: with the prior " << e_with << " m, without "
                                  << e_without << " m; cross-track " << a.estimate.back().y - a.truth.back().y
                                  << " m, yaw " << a.final_yaw_error_deg << " deg");
  CHECK(a.path_length > 190.0);
  // Without the prior the scans, whose sensor-attached artefacts look alike from scan to
  // scan, pull the along-track motion toward standing still; the prior and lock hold it.
  CHECK(e_without > 2.0 * e_with);
  check_holds_track(a);
  // Where the data left the track loose and the prior held it, the reported sigma along it is
  // the prior's, tens of centimetres, not the few centimetres the fit alone would claim.
  // (Before the velocity is trusted nothing holds it, and such a scan reports no sigma.)
  std::size_t held = 0;
  double smallest_held_sigma = 1e9;
  for (const Result& r : a.results) {
    if (r.status != Status::Degraded || std::isnan(r.covariance[0])) continue;
    ++held;
    smallest_held_sigma = std::min(smallest_held_sigma, std::sqrt(r.covariance[0]));
  }
  INFO(held << " degraded scans held by the prior, smallest along-track sigma " << smallest_held_sigma << " m");
  CHECK(held > 20);
  CHECK(smallest_held_sigma > 0.1);

  // With the Doppler shift, corrected: the two first scans, registered before any velocity is
  // known, carry alike Doppler bends when left uncorrected, and along the walls those fit "no
  // motion" best. The start search judges each start with both scans corrected (and
  // de-skewed) for the motion it implies, so the poles decide the first pair.
  const synth::ScanSpec doppler_spec = test_spec();
  const Config corrected = *preset("cfeard");
  REQUIRE(corrected.sensor.doppler_s == doppler_spec.doppler_s);
  const auto d = test::run_drive(corrected, traj, corridor, doppler_spec, 80);
  INFO("with the Doppler shift: along-track " << d.estimate.back().x - d.truth.back().x << " m, cross-track "
                                              << d.estimate.back().y - d.truth.back().y << " m, yaw "
                                              << d.final_yaw_error_deg << " deg");
  check_holds_track(d);
}

TEST_CASE("from rest down a featureless corridor the estimate says it is degraded", "[odometry]") {
  // 1 s at rest, then 0 -> 10 m/s over 3 s. Nothing in these scans tells the along-track motion
  // from standing still (the velocity is never trusted, so the prior and lock never act): every
  // preset's estimate stays near the start (docs/accuracy.md, "An eleventh round"). What is
  // guarded is that it says so: once the estimate is a metre off, no scan may be reported Ok,
  // and none may report a sigma (a small one would read as confidence in the guess).
  const synth::World corridor = featureless_corridor();
  const synth::Trajectory traj(synth::Trajectory::ramped({{1.0, 0.0, 0.0}, {19.0, 10.0, 0.0}}, 3.0));
  synth::ScanSpec spec = test_spec();
  spec.doppler_s = 0.0;
  const auto run = [&](const Config& config) {
    const auto d = test::run_drive(config, traj, corridor, spec, 80);
    std::size_t off = 0;
    std::size_t off_and_ok = 0;
    std::size_t off_with_sigma = 0;
    for (std::size_t i = 1; i < d.results.size(); ++i) {
      if ((d.estimate[i].t() - d.truth[i].t()).norm() < 1.0) continue;
      ++off;
      off_and_ok += d.results[i].status == Status::Ok;
      off_with_sigma += !std::isnan(d.results[i].covariance[0]);
    }
    INFO("along-track error at the end " << d.estimate.back().x - d.truth.back().x << " m; " << off
                                         << " scans a metre or more off, " << off_and_ok << " of them Ok, "
                                         << off_with_sigma << " with a sigma");
    // What the test exercises while the case is unsolved; a fix makes this fail, and the test
    // should then check that the drive is tracked instead.
    CHECK(off > 40);
    return std::pair{off_and_ok, off_with_sigma};
  };
  Config config = *preset("cfeard");
  config.sensor.doppler_s = 0.0;
  const auto honest = run(config);
  CHECK(honest.first == 0);
  CHECK(honest.second == 0);
  // The guard bites: with the degeneracy threshold lowered, the same scans read Ok, with a sigma.
  Config blind = config;
  blind.registration.degenerate_eigenvalue = 1.0;
  const auto fooled = run(blind);
  CHECK(fooled.first > 10);
  CHECK(fooled.second > 10);
}
