// The KITTI metric on trajectories whose errors can be worked out by hand.
#include <catch2/catch.hpp>

#include <numbers>

#include "cfear/eval/evaluation.hpp"
#include "cfear/eval/kitti_metric.hpp"
#include "eval_fixtures.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

namespace {
constexpr double kDegPer100m = 180.0 / std::numbers::pi * 100.0;
}

TEST_CASE("kitti metric: identical trajectories give zero error") {
  const auto gt = test::circle(1200, 80.0, 1.0);
  const auto segments = eval::kitti_segments(gt.poses, gt.poses);
  REQUIRE(segments.size() > 100);
  const auto summary = eval::summarize(segments);
  CHECK(summary.translation_pct == Approx(0.0).margin(1e-9));
  // acos near 1 (as the devkit computes it) resolves angles only to ~1e-8 rad.
  CHECK(summary.rotation_deg_per_100m == Approx(0.0).margin(1e-5));
}

TEST_CASE("kitti metric: a segment ends at the first frame strictly beyond the length") {
  // Frames 1 m apart: d_100 = 100 is not > 100, so the 100 m segment from frame 0 ends at 101.
  const auto gt = test::straight_line(150);
  const auto segments = eval::kitti_segments(gt.poses, gt.poses);
  REQUIRE_FALSE(segments.empty());
  CHECK(segments.front().first_frame == 0);
  CHECK(segments.front().last_frame == 101);
  CHECK(segments.front().length_m == 100.0);
  // starts 0, 10, …, 40 have a frame beyond +100 m (the last frame is 149); 50 has not
  CHECK(segments.size() == 5);
  CHECK(segments.back().first_frame == 40);
}

TEST_CASE("kitti metric: a constant scale error gives exactly that translation error") {
  // est = 1.02 × gt along a line: every segment's error is 0.02 × (its GT distance) / L, and the
  // GT distance of an L-metre segment is L + 1 with 1 m frames.
  const auto gt = test::straight_line(1001);
  const auto est = test::straight_line(1001, 1.0, 1.02);
  const auto segments = eval::kitti_segments(gt.poses, est.poses);
  double expected = 0.0;
  std::size_t count = 0;
  for (const double length : eval::kKittiLengths)
    for (std::size_t first = 0; first + static_cast<std::size_t>(length) + 1 <= 1000; first += 10) {
      expected += 0.02 * (length + 1.0) / length;
      ++count;
    }
  REQUIRE(segments.size() == count);
  const auto summary = eval::summarize(segments);
  CHECK(summary.translation_pct == Approx(100.0 * expected / static_cast<double>(count)).epsilon(1e-12));
  CHECK(summary.rotation_deg_per_100m == Approx(0.0).margin(1e-12));
  for (const auto& s : segments) CHECK(s.translation == Approx(0.02 * (s.length_m + 1.0) / s.length_m));
}

TEST_CASE("kitti metric: a constant heading drift gives exactly that rotation error") {
  // The estimate turns by delta per frame while the ground truth goes straight: the rotation
  // error of a segment from f to l is delta × (l − f) / L = delta × (L + 1) / L.
  const double delta = 0.001;  // rad per 1 m frame
  const auto gt = test::straight_line(901);
  const auto est = test::straight_line(901, 1.0, 1.0, [&](std::size_t i) { return delta * static_cast<double>(i); });
  const auto segments = eval::kitti_segments(gt.poses, est.poses);
  REQUIRE_FALSE(segments.empty());
  for (const auto& s : segments)
    CHECK(s.rotation_rad_per_m == Approx(delta * (s.length_m + 1.0) / s.length_m).epsilon(1e-9));
  const auto by_length = eval::summarize_by_length(segments);
  REQUIRE(by_length.size() == 8);
  CHECK(by_length[0].summary.rotation_deg_per_100m == Approx(delta * 101.0 / 100.0 * kDegPer100m));
  CHECK(by_length[7].summary.rotation_deg_per_100m == Approx(delta * 801.0 / 800.0 * kDegPer100m));
}

TEST_CASE("kitti metric: the step sets the start frames") {
  const auto gt = test::straight_line(301);
  CHECK(eval::kitti_segments(gt.poses, gt.poses, 10).size() == 30);  // 100 m: 20 starts, 200 m: 10
  CHECK(eval::kitti_segments(gt.poses, gt.poses, 5).size() == 60);
  CHECK_THROWS(eval::kitti_segments(gt.poses, gt.poses, 0));
}

TEST_CASE("kitti metric: too short a trajectory reports no segment") {
  auto gt = test::straight_line(51);  // 50 m
  const auto result = eval::evaluate_sequence("short", gt, gt, {});
  CHECK_FALSE(result.has_segments());
  CHECK_THAT(result.no_segment_message(), Contains("no segment") && Contains("50.0 m"));
  const auto report = eval::make_report({result}, {});
  CHECK(report.pooled.segments == 0);
  CHECK_THAT(eval::format_report(report), Contains("no segment"));
  CHECK_THAT(eval::report_json(report), Contains("\"kitti\": null") && Contains("no segment"));
}

TEST_CASE("kitti metric: pooled mean and mean of sequence means differ as defined") {
  // A: 200 m, scale 1 %: ten 100 m segments of 1 % × 101/100.
  // B: 300 m, scale 3 %: twenty 100 m segments of 3 % × 101/100, ten 200 m of 3 % × 201/200.
  const auto a = eval::evaluate_sequence("a", test::straight_line(201), test::straight_line(201, 1.0, 1.01), {});
  const auto b = eval::evaluate_sequence("b", test::straight_line(301), test::straight_line(301, 1.0, 1.03), {});
  REQUIRE(a.segments.size() == 10);
  REQUIRE(b.segments.size() == 30);
  const double ea = 1.0 * 1.01;
  const double eb100 = 3.0 * 1.01;
  const double eb200 = 3.0 * 201.0 / 200.0;
  const auto report = eval::make_report({a, b}, {});
  CHECK(report.pooled.segments == 40);
  CHECK(report.pooled.translation_pct == Approx((10 * ea + 20 * eb100 + 10 * eb200) / 40.0));
  CHECK(report.sequence_mean.translation_pct == Approx((ea + (20 * eb100 + 10 * eb200) / 30.0) / 2.0));
  CHECK(report.sequences_with_segments == 2);
}
