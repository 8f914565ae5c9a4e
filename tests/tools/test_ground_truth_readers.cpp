// Dataset ground-truth files and timestamp parsing.
#include <catch2/catch.hpp>

#include <cstdio>
#include <numbers>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "radar_fixtures.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

TEST_CASE("timestamps parse exactly in every unit") {
  using datasets::parse_stamp_ns;
  CHECK(parse_stamp_ns("1547131046.353776") == 1547131046'353776000);
  CHECK(parse_stamp_ns("1574859771.744660272") == 1574859771'744660272);
  CHECK(parse_stamp_ns("0.25") == 250'000'000);
  CHECK(parse_stamp_ns("12") == 12'000'000'000);                       // seconds
  CHECK(parse_stamp_ns("1547131046353") == 1547131046'353000000);      // ms
  CHECK(parse_stamp_ns("1547131046353776") == 1547131046'353776000);   // µs
  CHECK(parse_stamp_ns("1564718976161407002") == 1564718976161407002); // ns
  CHECK_FALSE(parse_stamp_ns("12a").has_value());
  CHECK_FALSE(parse_stamp_ns("1.2.3").has_value());
  CHECK_FALSE(parse_stamp_ns("").has_value());
}

TEST_CASE("oxford radar_odometry.csv chains relative poses read in Oxford's frame (y right, z down)") {
  test::TempDir tmp;
  // Four steps of 10 m forward, each followed by yaw +90° about Oxford's down axis: a right turn,
  // so a closed square on the right-hand side in the z-up odometry frame.
  std::string csv =
      "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
      "destination_radar_timestamp\n";
  char yaw[32];
  std::snprintf(yaw, sizeof(yaw), "%.17g", std::numbers::pi / 2);
  for (int i = 0; i < 4; ++i)
    csv += std::to_string(2000 + i) + "," + std::to_string(1999 + i) + ",10,0,0,0,0," + yaw + "," + std::to_string(1000 + i + 1) + "," +
           std::to_string(1000 + i) + "\n";
  test::write_text(tmp / "gt" / "radar_odometry.csv", csv);
  const auto trajectory = datasets::read_oxford_odometry(tmp / "gt" / "radar_odometry.csv");
  REQUIRE(trajectory.size() == 5);
  CHECK(trajectory.stamp_ns.front() == 1'999'000);  // destination_timestamp of row 1 (mid-sweep), µs -> ns
  CHECK(trajectory.stamp_ns.back() == 2'003'000);
  CHECK(trajectory.poses[1].translation().x() == Approx(10.0));
  CHECK(trajectory.poses[2].translation().x() == Approx(10.0));
  CHECK(trajectory.poses[2].translation().y() == Approx(-10.0));  // turned right, then 10 m along -y
  CHECK(trajectory.poses[4].translation().norm() == Approx(0.0).margin(1e-9));
  CHECK(trajectory.poses[4].linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9));

  SECTION("a lateral offset to Oxford's right is -y") {
    test::write_text(tmp / "right.csv", csv.substr(0, csv.find('\n') + 1) + "2000,1999,0,1.5,0,0,0,0,1001,1000\n");
    CHECK(datasets::read_oxford_odometry(tmp / "right.csv").poses[1].translation().y() == Approx(-1.5));
  }
  SECTION("a missing column is named") {
    test::write_text(tmp / "bad.csv", "source_timestamp,destination_timestamp,x,y,z,roll,pitch\n1,0,1,2,3,4,5\n");
    CHECK_THROWS_WITH(datasets::read_oxford_odometry(tmp / "bad.csv"), Contains("bad.csv:1") && Contains("'yaw'"));
  }
  SECTION("a bad number is named with its line") {
    test::write_text(tmp / "bad.csv", csv.substr(0, csv.find('\n') + 1) + "2000,1999,ten,0,0,0,0,0,1001,1000\n");
    CHECK_THROWS_WITH(datasets::read_oxford_odometry(tmp / "bad.csv"), Contains("bad.csv:2") && Contains("ten"));
  }
  SECTION("rows that do not chain are refused") {
    test::write_text(tmp / "gap.csv", csv.substr(0, csv.find('\n') + 1) + "2000,1999,1,0,0,0,0,0,1001,1000\n" +
                                          "2002,2001,1,0,0,0,0,0,1003,1002\n");
    CHECK_THROWS_WITH(datasets::read_oxford_odometry(tmp / "gap.csv"), Contains("gap.csv:3") && Contains("do not chain"));
  }
}

TEST_CASE("boreas and mulran ground truth rows become planar z-up poses") {
  test::TempDir tmp;
  // The real header; the second row has the radar's z-down roll (π): heading is still the yaw.
  test::write_text(tmp / "radar_poses.csv",
                   "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
                   "angvel_y,angvel_x\n"
                   "1606417230036848,100,200,3,0,0,0,0,0,1.5707963267948966,0,0,0\n"
                   "1606417230286848,101,200,3,0,0,0,3.14159,0.05,0.25,0,0,0\n");
  const auto boreas = datasets::read_boreas_poses(tmp / "radar_poses.csv");
  REQUIRE(boreas.size() == 2);
  CHECK(boreas.stamp_ns[0] == 1606417230036848000);
  CHECK(boreas.poses[0].translation().isApprox(Eigen::Vector3d(100, 200, 0)));
  CHECK((boreas.poses[0].linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  CHECK(boreas.poses[1].linear().isApprox(datasets::planar_pose(0, 0, 0.25).linear(), 1e-12));
  CHECK(datasets::is_boreas_poses_header("t,x,y,z,vx,vy,vz,r,p,y,wz,wy,wx"));  // the documented short form
  CHECK_FALSE(datasets::is_boreas_poses_header("t,x,y,z,vx,vy,vz,r,p,y"));

  test::write_text(tmp / "global_pose.csv",
                   "1564718964682320000,0,-1,0,353000.5,1,0,0,4026000.25,0,0,1,19.5\n"
                   "1564718964932320000,1,0,0,353001.5,0,1,0,4026000.25,0,0,1,19.5\n");
  const auto mulran = datasets::read_mulran_poses(tmp / "global_pose.csv");
  REQUIRE(mulran.size() == 2);
  CHECK(mulran.stamp_ns[1] == 1564718964932320000);
  CHECK(mulran.poses[0].translation().isApprox(Eigen::Vector3d(353000.5, 4026000.25, 0.0)));
  CHECK(mulran.poses[0].linear()(0, 1) == Approx(-1.0));

  SECTION("an unknown header is refused") {
    test::write_text(tmp / "other.csv", "time,e,n\n1606417230036848,100,200,3,0,0,0,0,0,0,0,0,0\n");
    CHECK_THROWS_WITH(datasets::read_boreas_poses(tmp / "other.csv"), Contains("other.csv:1") && Contains("header"));
  }
  SECTION("too few fields") {
    test::write_text(tmp / "short.csv", "1564718964682320000,0,-1,0\n");
    CHECK_THROWS_WITH(datasets::read_mulran_poses(tmp / "short.csv"), Contains("short.csv:1") && Contains("13 fields"));
  }
  SECTION("stamps not increasing") {
    test::write_text(tmp / "back.csv",
                     "1564718964932320000,1,0,0,0,0,1,0,0,0,0,1,0\n1564718964682320000,1,0,0,0,0,1,0,0,0,0,1,0\n");
    CHECK_THROWS_WITH(datasets::read_mulran_poses(tmp / "back.csv"), Contains("not strictly increasing"));
  }
}
