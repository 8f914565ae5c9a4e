// Pose files, time association with interpolation, RPE and the SE(2) alignment of ATE.
#include <catch2/catch.hpp>

#include <numbers>

#include "cfear/eval/associate.hpp"
#include "cfear/eval/pose_io.hpp"
#include "cfear/eval/trajectory_errors.hpp"
#include "eval_fixtures.hpp"
#include "radar_fixtures.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

namespace {

datasets::Trajectory stamped(std::vector<std::int64_t> stamps, std::vector<Eigen::Isometry3d> poses) {
  datasets::Trajectory t;
  t.stamp_ns = std::move(stamps);
  t.poses = std::move(poses);
  return t;
}

}  // namespace

TEST_CASE("interpolation is linear in position and slerp in rotation") {
  const auto gt = stamped({0, 1'000'000'000, 2'000'000'000},
                          {datasets::planar_pose(0, 0, 0), datasets::planar_pose(10, 0, 0.2),
                           datasets::planar_pose(20, 4, 0.4)});
  const auto mid = eval::interpolate(gt, 500'000'000, 2'000'000'000);
  REQUIRE(mid);
  CHECK(mid->translation().x() == Approx(5.0));
  CHECK(Eigen::AngleAxisd(mid->linear()).angle() == Approx(0.1));
  const auto late = eval::interpolate(gt, 1'750'000'000, 2'000'000'000);
  REQUIRE(late);
  CHECK(late->translation().x() == Approx(17.5));
  CHECK(late->translation().y() == Approx(3.0));
  CHECK(eval::interpolate(gt, 2'000'000'000, 1)->translation().x() == Approx(20.0));  // exact stamp
  CHECK(eval::interpolate(gt, -1'000, 2'000'000'000)->translation().x() == 0.0);  // 1 µs of rounding
  CHECK_FALSE(eval::interpolate(gt, -1'001, 2'000'000'000));
  CHECK_FALSE(eval::interpolate(gt, 2'000'001'001, 2'000'000'000));
  CHECK_FALSE(eval::interpolate(gt, 500'000'000, 999'999'999));  // gap longer than allowed
}

TEST_CASE("association by time keeps estimates inside the ground truth span") {
  const auto gt = stamped({0, 1'000'000'000, 2'000'000'000},
                          {datasets::planar_pose(0, 0, 0), datasets::planar_pose(10, 0, 0), datasets::planar_pose(20, 0, 0)});
  datasets::Trajectory est;
  for (int i = 0; i < 10; ++i) {
    est.stamp_ns.push_back(i * 250'000'000LL);
    est.poses.push_back(datasets::planar_pose(2.5 * i, 0, 0));
  }
  const auto pairs = eval::associate(gt, est, 2'000'000'000);
  CHECK(pairs.est.size() == 9);  // 0 … 2 s
  CHECK(pairs.dropped == 1);     // 2.25 s
  for (std::size_t i = 0; i < pairs.est.size(); ++i)
    CHECK(pairs.gt.poses[i].translation().x() == Approx(pairs.est.poses[i].translation().x()));

  SECTION("unstamped files need equal counts") {
    CHECK_THROWS_WITH(eval::associate(test::straight_line(5), test::straight_line(6), 1),
                      Contains("5 poses") && Contains("--est-times"));
  }
  SECTION("a stamp within 1 µs of a ground-truth stamp takes that pose, even just outside the span") {
    auto rounded = est;
    rounded.stamp_ns = {-1'000, 999'999'500, 2'000'001'000};
    rounded.poses.resize(3);
    const auto kept = eval::associate(gt, rounded, 2'000'000'000);
    REQUIRE(kept.est.size() == 3);
    CHECK(kept.gt.poses[0].translation().x() == 0.0);  // exactly, not interpolated
    CHECK(kept.gt.poses[1].translation().x() == 10.0);
    CHECK(kept.gt.poses[2].translation().x() == 20.0);
    rounded.stamp_ns = {-1'001, 1'000'000'000, 1'500'000'000, 2'000'001'001};
    rounded.poses.resize(4);
    CHECK(eval::associate(gt, rounded, 2'000'000'000).dropped == 2);
  }
  SECTION("stamps on one side only") {
    CHECK_THROWS_WITH(eval::associate(gt, test::straight_line(3), 1), Contains("estimate has no timestamps"));
  }
  SECTION("different clocks") {
    auto shifted = est;
    for (auto& s : shifted.stamp_ns) s += 1'000'000'000'000;
    CHECK_THROWS_WITH(eval::associate(gt, shifted, 2'000'000'000), Contains("same clock"));
  }
}

TEST_CASE("SE(2) alignment recovers a known transform and ATE is then zero") {
  const auto gt = test::circle(300, 40.0, 0.7);
  const double yaw = 0.7;
  const Eigen::Vector2d t(3.0, -2.0);
  datasets::Trajectory est;
  const Eigen::Isometry3d transform = datasets::planar_pose(t.x(), t.y(), yaw);
  for (const auto& pose : gt.poses) est.poses.push_back(transform.inverse() * pose);  // gt = T · est
  const auto alignment = eval::align_se2(gt.poses, est.poses);
  CHECK(alignment.yaw == Approx(yaw));
  CHECK(alignment.translation.x() == Approx(3.0));
  CHECK(alignment.translation.y() == Approx(-2.0));
  const auto ate = eval::absolute_trajectory_error(gt.poses, est.poses);
  CHECK(ate.rmse_m == Approx(0.0).margin(1e-9));

  SECTION("a known offset that no rigid motion removes") {
    // Alternate ±0.5 m sideways along a 300 m line: the best alignment leaves 0.5 m RMSE (less a
    // 2e-5 relative bit that a 3e-5 rad rotation buys back).
    const auto straight = test::straight_line(300);
    auto zigzag = straight;
    for (std::size_t i = 0; i < zigzag.poses.size(); ++i) zigzag.poses[i].translation().y() = i % 2 ? 0.5 : -0.5;
    CHECK(eval::absolute_trajectory_error(straight.poses, zigzag.poses).rmse_m == Approx(0.5).epsilon(1e-4));
  }
}

TEST_CASE("relative pose error over consecutive frames") {
  const auto gt = test::straight_line(101);
  CHECK(eval::relative_pose_error(gt.poses, gt.poses).mean_translation_m == Approx(0.0).margin(1e-12));
  const auto est = test::straight_line(101, 1.0, 1.05);
  const auto rpe = eval::relative_pose_error(gt.poses, est.poses);
  CHECK(rpe.pairs == 100);
  CHECK(rpe.mean_translation_m == Approx(0.05));
  CHECK(rpe.first_translation_m == Approx(0.05));
  CHECK(rpe.later_mean_translation_m == Approx(0.05));

  SECTION("the first pair apart from the later ones") {
    // Only the first step is off (1.3 m for 1 m): the first pair carries all of the error.
    auto first_off = gt;
    for (std::size_t i = 1; i < first_off.poses.size(); ++i) first_off.poses[i].translation().x() += 0.3;
    const auto e = eval::relative_pose_error(gt.poses, first_off.poses);
    CHECK(e.first_translation_m == Approx(0.3));
    CHECK(e.later_mean_translation_m == Approx(0.0).margin(1e-12));
    CHECK(e.mean_translation_m == Approx(0.3 / 100));
    const auto one = eval::relative_pose_error(std::vector(gt.poses.begin(), gt.poses.begin() + 2),
                                               std::vector(first_off.poses.begin(), first_off.poses.begin() + 2));
    CHECK(one.first_translation_m == Approx(0.3));
    CHECK(one.later_mean_translation_m == 0.0);  // no later pair
  }
  const auto turning = test::straight_line(101, 1.0, 1.0, [](std::size_t i) { return 0.01 * static_cast<double>(i); });
  CHECK(eval::relative_pose_error(gt.poses, turning.poses).mean_rotation_deg == Approx(0.01 * 180.0 / std::numbers::pi));

  SECTION("median and maximum of the per-pair errors") {
    // Five pairs: steps of 1.0, 1.1, 1.0, 1.3, 1.2 m against 1 m, and a 0.02 rad turn in the last.
    const std::vector<double> steps = {1.0, 1.1, 1.0, 1.3, 1.2};
    auto uneven = test::straight_line(6);
    double x = 0.0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      x += steps[i];
      uneven.poses[i + 1] = datasets::planar_pose(x, 0.0, i == 4 ? 0.02 : 0.0);
    }
    const auto pairs = eval::pair_errors(test::straight_line(6).poses, uneven.poses);
    REQUIRE(pairs.size() == 5);
    CHECK(pairs[1].translation_m == Approx(0.1));
    const auto e = eval::relative_pose_error(test::straight_line(6).poses, uneven.poses);
    CHECK(e.pairs == 5);
    CHECK(e.mean_translation_m == Approx((0.0 + 0.1 + 0.0 + 0.3 + 0.2) / 5));
    CHECK(e.median_translation_m == Approx(0.1));
    CHECK(e.max_translation_m == Approx(0.3));
    CHECK(e.max_rotation_deg == Approx(0.02 * 180.0 / std::numbers::pi));
    CHECK(e.median_rotation_deg == Approx(0.0).margin(1e-12));
    // The first pair on its own (exact), the later four averaged without it.
    CHECK(e.first_translation_m == Approx(0.0).margin(1e-12));
    CHECK(e.later_mean_translation_m == Approx((0.1 + 0.0 + 0.3 + 0.2) / 4));
    CHECK(e.later_mean_rotation_deg == Approx(0.02 * 180.0 / std::numbers::pi / 4));
    const auto even = eval::relative_pose_error(test::straight_line(5).poses, std::vector(uneven.poses.begin(), uneven.poses.begin() + 5));
    CHECK(even.median_translation_m == Approx(0.05));  // mean of 0.0 and 0.1
  }
}

TEST_CASE("KITTI and TUM pose files round-trip and are detected") {
  test::TempDir tmp;
  auto trajectory = test::circle(20, 10.0, 1.0);
  for (std::size_t i = 0; i < trajectory.size(); ++i)
    trajectory.stamp_ns.push_back(1547131046'353776000 + static_cast<std::int64_t>(i) * 250'000'000);
  eval::write_kitti(tmp / "poses.txt", trajectory);
  eval::write_tum(tmp / "poses.tum", trajectory);
  CHECK(eval::detect_pose_format(tmp / "poses.txt") == eval::PoseFormat::Kitti);
  CHECK(eval::detect_pose_format(tmp / "poses.tum") == eval::PoseFormat::Tum);
  const auto kitti = eval::read_trajectory(tmp / "poses.txt");
  const auto tum = eval::read_trajectory(tmp / "poses.tum");
  REQUIRE(kitti.size() == 20);
  REQUIRE(tum.size() == 20);
  CHECK_FALSE(kitti.has_stamps());
  CHECK(tum.stamp_ns == trajectory.stamp_ns);
  for (std::size_t i = 0; i < 20; ++i) {
    CHECK(kitti.poses[i].isApprox(trajectory.poses[i], 1e-9));
    CHECK(tum.poses[i].isApprox(trajectory.poses[i], 1e-9));
  }

  SECTION("bad lines are named") {
    test::write_text(tmp / "bad.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
    CHECK_THROWS_WITH(eval::read_trajectory(tmp / "bad.txt"), Contains("bad.txt:2") && Contains("12 numbers"));
    test::write_text(tmp / "bad.tum", "0.1 0 0 0 0 0 0 1\n0.2 0 0 0 0 0 nan 1\n");
    CHECK_THROWS_WITH(eval::read_trajectory(tmp / "bad.tum"), Contains("bad.tum:2"));
    test::write_text(tmp / "odd.txt", "1 2 3 4 5\n");
    CHECK_THROWS_WITH(eval::read_trajectory(tmp / "odd.txt"), Contains("odd.txt:1") && Contains("fit no format") && Contains("--gt-format"));
    CHECK_THROWS_WITH(eval::read_trajectory(tmp / "absent.txt"), Contains("absent.txt"));
  }
  SECTION("dataset ground truth is detected by its header") {
    test::write_text(tmp / "radar_odometry.csv",
                     "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
                     "destination_radar_timestamp\n2,1,1,0,0,0,0,0,2,1\n");
    CHECK(eval::detect_pose_format(tmp / "radar_odometry.csv") == eval::PoseFormat::Oxford);
    CHECK(eval::read_trajectory(tmp / "radar_odometry.csv").size() == 2);
    test::write_text(tmp / "radar_poses.csv",
                     "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
                     "angvel_y,angvel_x\n1630597331060160,623422.85,4848820.47,153.97,0,0,0,3.126,0.03,0.25,0,0,0\n");
    CHECK(eval::detect_pose_format(tmp / "radar_poses.csv") == eval::PoseFormat::Boreas);
  }
  SECTION("MulRan's headerless 13 columns are recognised by their rotation; anything else is refused") {
    test::write_text(tmp / "global_pose.csv", "1564718964682320000,0,-1,0,353000.5,1,0,0,4026000.25,0,0,1,19.5\n");
    CHECK(eval::detect_pose_format(tmp / "global_pose.csv") == eval::PoseFormat::Mulran);
    // Boreas' columns without its header: 13 numbers, no rotation matrix among them.
    test::write_text(tmp / "headless.csv",
                     "1630597331060160,623422.85,4848820.47,153.97,0,0,0,3.126,0.03,0.25,0,0,0\n");
    CHECK_THROWS_WITH(eval::detect_pose_format(tmp / "headless.csv"), Contains("13 numbers") && Contains("--gt-format"));
    test::write_text(tmp / "named.csv", "time,x,y,yaw\n1,2,3,4\n");
    CHECK_THROWS_WITH(eval::detect_pose_format(tmp / "named.csv"), Contains("named.csv:1") && Contains("no header") &&
                                                                       Contains("--gt-format"));
    test::write_text(tmp / "scaled.txt", "2 0 0 1 0 2 0 0 0 0 2 0\n");  // 12 numbers, not [R|t]
    CHECK_THROWS_WITH(eval::detect_pose_format(tmp / "scaled.txt"), Contains("--gt-format"));
  }
}
