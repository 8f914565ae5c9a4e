// Bad input never crashes: each case yields a status and a prediction-only pose.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cfear/odometry.hpp"
#include "synthetic_world.hpp"

using namespace cfear;

namespace {

struct Fixture {
  synth::Trajectory traj{{{10.0, 8.0, 0.0}}};
  synth::World world = synth::world_along(traj, 4);
  synth::ScanSpec spec = [] {
    synth::ScanSpec s;
    s.bins = 1500;
    return s;
  }();
  synth::Rng rng{2};
  synth::ScanBuffer buf;
  Odometry odo;
  int next = 0;

  explicit Fixture(const char* preset_name = "cfear-1") : odo(*preset(preset_name)) {}

  const Result& good() {
    synth::render(world, traj, 0.25 * next, 1'000'000'000 + 250'000'000LL * next, spec, rng, buf);
    ++next;
    return odo.process(buf.view());
  }
};

}  // namespace

TEST_CASE("the scan's reference time of extreme stamps does not overflow", "[bad-input]") {
  constexpr std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  std::int64_t stamps[2] = {lo, hi};
  PolarScanView v;
  v.azimuth_count = 2;
  v.stamp_ns = stamps;
  CHECK(reference_time_ns(v) == -1);  // the midpoint, rounded toward the first stamp
  stamps[0] = hi;
  stamps[1] = lo;
  CHECK(reference_time_ns(v) == 0);
  stamps[0] = 1'000;
  stamps[1] = 2'001;
  CHECK(reference_time_ns(v) == 1'500);
}

TEST_CASE("structurally bad scans are rejected with a reason", "[bad-input]") {
  Fixture f;
  for (int i = 0; i < 4; ++i) f.good();
  const Result& ok = f.good();
  REQUIRE((ok.status == Status::Ok || ok.status == Status::Degraded));
  const Pose2 last = ok.pose;
  const auto expect = [&](const PolarScanView& v, InputError e) {
    const Result& r = f.odo.process(v);
    CHECK(r.status == Status::InvalidInput);
    CHECK(r.input_error == e);
    CHECK(r.pose.x == last.x);
    CHECK(r.pose.y == last.y);
    CHECK(std::string(to_string(r.input_error)) != "unknown");
  };
  PolarScanView empty;
  expect(empty, InputError::EmptyScan);
  PolarScanView v = f.buf.view();
  v.bins8 = nullptr;
  expect(v, InputError::NullData);
  v = f.buf.view();
  v.stamp_ns = nullptr;
  expect(v, InputError::NullData);
  v = f.buf.view();
  v.azimuth_count = 401;  // capacity is 400
  expect(v, InputError::OverCapacity);
  v = f.buf.view();
  v.bin_count = 5000;
  v.row_stride = 5000;
  expect(v, InputError::OverCapacity);
  v = f.buf.view();
  v.range_resolution_m = std::numeric_limits<double>::quiet_NaN();
  expect(v, InputError::BadResolution);
  v.range_resolution_m = -0.1;
  expect(v, InputError::BadResolution);
  v = f.buf.view();
  v.range_offset_m = std::numeric_limits<double>::infinity();
  expect(v, InputError::BadResolution);
  v = f.buf.view();
  v.row_stride = 10;
  expect(v, InputError::BadStride);
  std::vector<double> angles = f.buf.angles;
  angles[17] = std::numeric_limits<double>::infinity();
  v = f.buf.view();
  v.azimuth_rad = angles.data();
  expect(v, InputError::BadAngle);
  std::vector<std::int64_t> stamps = f.buf.stamps;
  stamps[100] = stamps[99] - 1;  // backwards within the scan
  v = f.buf.view();
  v.stamp_ns = stamps.data();
  expect(v, InputError::NonMonotonicTime);
  // The same scan again: older than the previous one.
  f.next -= 1;
  synth::render(f.world, f.traj, 0.25 * (f.next - 1), 1'000'000'000 + 250'000'000LL * (f.next - 1), f.spec, f.rng,
                f.buf);
  expect(f.buf.view(), InputError::NonMonotonicTime);
  // After all that, good scans track again.
  f.next += 1;
  const Status again = f.good().status;
  CHECK((again == Status::Ok || again == Status::Degraded));
}

TEST_CASE("all-zero and saturated scans give prediction-only or degraded results", "[bad-input]") {
  Fixture f;
  for (int i = 0; i < 4; ++i) f.good();
  const Velocity2 vel = f.good().velocity;
  REQUIRE(vel.vx == Approx(8.0).margin(1.0));  // cfear-1 here: +-0.6 m/s from scan to scan
  std::fill(f.buf.bins.begin(), f.buf.bins.end(), 0);
  for (auto& s : f.buf.stamps) s += 250'000'000;
  const Result zero = f.odo.process(f.buf.view());
  CHECK(zero.status == Status::PredictionOnly);
  CHECK(zero.point_count == 0);
  CHECK(zero.velocity.vx == vel.vx);
  std::fill(f.buf.bins.begin(), f.buf.bins.end(), 255);
  for (auto& s : f.buf.stamps) s += 250'000'000;
  const Result sat = f.odo.process(f.buf.view());
  CHECK(sat.point_count > 0);
  CHECK(std::isfinite(sat.pose.x));
  CHECK(std::isfinite(sat.pose.yaw));
  CHECK(sat.status != Status::InvalidInput);
  f.next += 2;
  const Result& back = f.good();
  CHECK(std::isfinite(back.pose.x));
}

TEST_CASE("too few surface points: prediction only, velocity kept", "[bad-input]") {
  Fixture f;
  for (int i = 0; i < 4; ++i) f.good();
  const Velocity2 before = f.good().velocity;
  REQUIRE(before.vx == Approx(8.0).margin(1.0));
  // Keep just 3 azimuths of returns: almost no surface points.
  for (std::uint32_t a = 3; a < f.buf.azimuths; ++a) {
    std::fill_n(f.buf.bins.begin() + static_cast<std::ptrdiff_t>(a * f.buf.bin_count), f.buf.bin_count, 0);
  }
  for (auto& s : f.buf.stamps) s += 250'000'000;
  const Result& p = f.odo.process(f.buf.view());
  CHECK(p.status == Status::PredictionOnly);
  CHECK(p.surface_point_count < 10);
  CHECK(p.velocity.vx == before.vx);  // kept, not re-estimated from nothing
  CHECK(p.pose.x > 0.0);  // predicted forward with the velocity
}

TEST_CASE("a covariance only where the data or the prior determined every direction: the rest report none and not zero", "[bad-input]") {
  const auto unmeasured = [](const Result& r) {
    return std::all_of(r.covariance.begin(), r.covariance.end(), [](double v) { return std::isnan(v); });
  };
  Fixture f("cfeard");
  const Result first = f.good();
  CHECK(first.status == Status::Initialising);
  CHECK(unmeasured(first));
  for (int i = 0; i < 3; ++i) f.good();
  const Result registered = f.good();
  REQUIRE(registered.status == Status::Ok);
  for (const int d : {0, 4, 8}) CHECK(registered.covariance[static_cast<std::size_t>(d)] > 0.0);
  // No returns at all: the pose is a prediction, and nothing measured it.
  std::fill(f.buf.bins.begin(), f.buf.bins.end(), 0);
  for (auto& s : f.buf.stamps) s += 250'000'000;
  const Result predicted = f.odo.process(f.buf.view());
  REQUIRE(predicted.status == Status::PredictionOnly);
  CHECK(unmeasured(predicted));
  // An unusable scan (its time runs backwards) is rejected, and nothing measured it either.
  const Result rejected = f.odo.process(f.buf.view());
  REQUIRE(rejected.status == Status::InvalidInput);
  CHECK(unmeasured(rejected));
  // A registration that left a direction loose, with no prior to hold it (the published
  // presets have none), measured nothing along it: none either. The same scene, for cfear-1.
  Fixture published;
  for (int i = 0; i < 4; ++i) published.good();
  const Result loose = published.good();
  REQUIRE(loose.status == Status::Degraded);
  CHECK(unmeasured(loose));
}

TEST_CASE("bad parameters are rejected at construction naming the parameter", "[bad-input]") {
  Config c = *preset("cfear-1");
  c.filter.z_min = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(Odometry(c), std::invalid_argument);
  try {
    Odometry o(c);
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("filter.z_min") != std::string::npos);
  }
  c = *preset("cfear-1");
  c.keyframes.window = 0;
  CHECK_THROWS_WITH(Odometry(c), Catch::Contains("keyframes.window"));
  c = *preset("cfear-1");
  c.surface.resolution_m = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(Odometry(c), Catch::Contains("surface.resolution_m"));
  c = *preset("cfear-1");
  c.capacity.max_points = 0;
  CHECK_THROWS_WITH(Odometry(c), Catch::Contains("capacity.max_points"));
}
