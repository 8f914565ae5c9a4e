// The estimator (cfear::core) on simulated sequences streamed through SimSource: end-to-end
// check that simulator, ground truth and estimator share one convention. Label accuracy
// (release build): each run renders ~150 CTS350-X scans.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "cfear/config.hpp"
#include "cfear/odometry.hpp"
#include "cfear/sim/sensor_model.hpp"
#include "cfear/sim/sequence.hpp"

using namespace cfear::sim;

namespace {
struct Run {
  double endpoint_error_m = 0.0;
  double distance_m = 0.0;
  int failures = 0;  // prediction-only or invalid scans
};

Run run(bool data_clockwise, bool estimator_clockwise) {
  SequenceSpec spec;
  spec.world = WorldKind::Urban;
  spec.seed = 31;
  spec.length_m = 250.0;
  spec.sensor = "cts350x";
  spec.clockwise = data_clockwise;
  spec.moving_vehicles = 3;
  auto seq = std::make_shared<const Sequence>(spec);
  // The default, which corrects the simulated sensor's Doppler shift as a real one's.
  cfear::Config config = *cfear::preset("cfeard", "cts350x");
  config.sensor.clockwise = estimator_clockwise;
  cfear::Odometry odometry(config);
  SimSource source(seq);
  cfear::datasets::OwnedScan scan;
  Run r;
  const Pose first = seq->ground_truth(0).pose;
  Pose last_gt;
  cfear::Pose2 last_est;
  Pose previous = first;
  std::size_t k = 0;
  while (source.next(scan)) {
    const cfear::Result& result = odometry.process(scan.view());
    if (result.status == cfear::Status::PredictionOnly || result.status == cfear::Status::InvalidInput) ++r.failures;
    const Pose gt = seq->ground_truth(k++).pose;
    r.distance_m += std::hypot(gt.x - previous.x, gt.y - previous.y);
    previous = gt;
    last_gt = between(first, gt);
    last_est = result.pose;
  }
  r.endpoint_error_m = std::hypot(last_est.x - last_gt.x, last_est.y - last_gt.y);
  return r;
}
}  // namespace

TEST_CASE("the default tracks a simulated urban drive to within 2 % of the distance") {
  const Run r = run(false, false);
  INFO("endpoint error " << r.endpoint_error_m << " m over " << r.distance_m << " m, failures " << r.failures);
  CHECK(r.distance_m > 240.0);
  CHECK(r.endpoint_error_m < 0.02 * r.distance_m);
  CHECK(r.failures <= 2);
}

TEST_CASE("clockwise data is tracked with sensor.clockwise and mirrored without it") {
  const Run right = run(true, true);
  INFO("with the flag: " << right.endpoint_error_m << " m over " << right.distance_m << " m");
  CHECK(right.endpoint_error_m < 0.02 * right.distance_m);
  const Run wrong = run(true, false);
  INFO("without the flag: " << wrong.endpoint_error_m << " m");
  CHECK(wrong.endpoint_error_m > 0.1 * wrong.distance_m);
}

TEST_CASE("the simulated sensors carry the Doppler factor the estimator corrects for them") {
  for (const char* name : {"cts350x", "cir204"}) {
    INFO(name);
    CHECK(sensor_preset(name)->doppler_s == cfear::sensor_doppler_s(name));
    CHECK(cfear::preset("cfeard", name)->sensor.doppler_s == cfear::sensor_doppler_s(name));
  }
  CHECK(cfear::sensor_doppler_s("cts350x") > 0.0);
}

TEST_CASE("a velocity the first registration left loose is not held: a sparse start from rest stays on track") {
  // Posts only, from rest (the accuracy suite's posts-only-1102, its first 20 scans): about
  // 15 surface points a scan. The first registration, with no velocity, leaves a mix of
  // lateral motion and yaw loose and reads 0.27 m sideways. Held by the prior and the lock as
  // if measured, that 1.1 m/s sideways velocity carried the estimate 2.7 m off the road within
  // 2.5 s; started from, not held, it is undone by the next registrations.
  SequenceSpec spec;
  spec.world = WorldKind::Posts;
  spec.seed = 1102;
  spec.length_m = 100.0;
  auto seq = std::make_shared<const Sequence>(spec);
  const cfear::Config config = *cfear::preset("cfeard", "cts350x");
  cfear::Odometry odometry(config);
  SimSource source(seq);
  cfear::datasets::OwnedScan scan;
  const Pose first = seq->ground_truth(0).pose;
  double worst_m = 0.0;
  cfear::Status first_status = cfear::Status::Ok;
  for (std::size_t k = 0; k < 20 && source.next(scan); ++k) {
    const cfear::Result& result = odometry.process(scan.view());
    if (k == 1) first_status = result.status;
    const Pose gt = between(first, seq->ground_truth(k).pose);
    worst_m = std::max(worst_m, std::hypot(result.pose.x - gt.x, result.pose.y - gt.y));
  }
  INFO("worst position error over the first 20 scans " << worst_m << " m");
  // The case the guard is for: the first registration was poorly constrained.
  CHECK(first_status == cfear::Status::Degraded);
  CHECK(worst_m < 0.5);
}
