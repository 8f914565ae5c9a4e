// The eval report (table, JSON) and the SVG plots.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "cfear/eval/evaluation.hpp"
#include "cfear/eval/plot_axes.hpp"
#include "cfear/eval/plots.hpp"
#include "eval_fixtures.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

eval::EvalReport two_sequences() {
  auto a = eval::evaluate_sequence("loop", test::circle(900, 60.0, 1.0), test::circle(900, 60.0, 1.01), {});
  auto b = eval::evaluate_sequence("line", test::straight_line(400), test::straight_line(400, 1.0, 1.02), {});
  return eval::make_report({a, b}, {});
}

}  // namespace

TEST_CASE("report table and JSON carry both KITTI summaries, RPE and ATE") {
  const auto report = two_sequences();
  const std::string table = eval::format_report(report);
  CHECK_THAT(table, Contains("loop") && Contains("line") && Contains("pooled over") && Contains("per-sequence means"));
  const std::string json = eval::report_json(report);
  CHECK_THAT(json, Contains("\"kitti_pooled\": {\"segments\": ") && Contains("\"kitti_sequence_mean\"") &&
                       Contains("\"rpe\"") && Contains("\"ate\": {\"alignment\": \"se2\"") &&
                       Contains("\"length_m\": 100, \"segments\"") && Contains("\"median_translation_m\"") &&
                       Contains("\"max_rotation_deg\"") && Contains("\"first_translation_m\"") &&
                       Contains("\"later_mean_translation_m\"") && Contains("\"distance_error_pct\": 2,"));
  CHECK_THAT(table, Contains("dist_%") && Contains("per-pair (RPE)") && Contains("median_m") && Contains("first_m"));
  CHECK(report.sequences[0].distance_error_pct == Approx(1.0).margin(1e-3));  // the circle driven 1 % faster
  CHECK(report.sequences[1].est_length_m == Approx(399 * 1.02));
  // Balanced braces and brackets: a cheap well-formedness check.
  CHECK(std::count(json.begin(), json.end(), '{') == std::count(json.begin(), json.end(), '}'));
  CHECK(std::count(json.begin(), json.end(), '[') == std::count(json.begin(), json.end(), ']'));
}

TEST_CASE("nice ticks are round numbers covering the range") {
  const auto ticks = eval::nice_ticks({-13.0, 87.0});
  REQUIRE(ticks.size() >= 4);
  CHECK(ticks.front() == Approx(-0.0).margin(1e-12));
  CHECK(ticks[1] - ticks[0] == Approx(20.0));
  CHECK(ticks.back() == Approx(80.0));
  const auto interval = eval::nice_interval({0.0, 2.37});
  CHECK(interval.lo == 0.0);
  CHECK(interval.hi == Approx(2.5));
}

TEST_CASE("equal aspect keeps metres square") {
  eval::PlotPanel panel(0, 0, 400, 200, {0, 100}, {0, 100});
  panel.make_equal_aspect();
  CHECK(panel.px(10) - panel.px(0) == Approx(panel.py(0) - panel.py(10)));
}

TEST_CASE("plots are written as SVG with trajectories, axes and legends") {
  test::TempDir tmp;
  const auto files = eval::write_plots(two_sequences(), tmp / "plots");
  REQUIRE(files.size() == 3);
  const std::string trajectory = slurp(tmp / "plots" / "trajectory_loop.svg");
  CHECK_THAT(trajectory, Contains("<svg") && Contains("<polyline") && Contains("x [m]") && Contains("ground truth") &&
                             Contains("estimate (aligned at start)"));
  const std::string errors = slurp(tmp / "plots" / "segment_errors.svg");
  CHECK_THAT(errors, Contains("segment length [m]") && Contains("translation error [%]") &&
                         Contains("rotation error [deg/100 m]") && Contains("all (pooled)"));

  SECTION("no segment error plot without segments") {
    const auto short_report =
        eval::make_report({eval::evaluate_sequence("short", test::straight_line(20), test::straight_line(20), {})}, {});
    CHECK(eval::segment_error_svg(short_report).empty());
    CHECK(eval::write_plots(short_report, tmp / "short").size() == 1);
  }
}
