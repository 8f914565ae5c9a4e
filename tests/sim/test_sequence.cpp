// Determinism, the streaming source and the on-disk outputs (Oxford PNG layout and the three
// ground-truth files) of a short simulated sequence.
#include <catch2/catch.hpp>

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/scan.hpp"
#include "cfear/sim/ground_truth.hpp"
#include "cfear/sim/oxford_writer.hpp"
#include "cfear/sim/rng.hpp"
#include "cfear/sim/sequence.hpp"
#include "sim_test_helpers.hpp"


using namespace cfear::sim;
using cfear::sim::test::temp_dir;
namespace fs = std::filesystem;

namespace {
SequenceSpec short_spec(WorldKind kind = WorldKind::Urban, std::uint64_t seed = 21) {
  SequenceSpec s;
  s.world = kind;
  s.seed = seed;
  s.duration_s = 2.5;
  s.sensor = "cir204";
  s.moving_vehicles = 4;
  return s;
}

cfear::datasets::OwnedScan render(const SequenceSpec& spec, std::size_t k) {
  auto seq = std::make_shared<const Sequence>(spec);
  SimSource src(seq);
  cfear::datasets::OwnedScan scan;
  for (std::size_t i = 0; i <= k; ++i) REQUIRE(src.next(scan));
  return scan;
}

std::vector<std::vector<double>> read_numbers(const fs::path& file, char sep, bool skip_header) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::vector<double>> rows;
  if (skip_header) std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    for (char& c : line) {
      if (c == sep) c = ' ';
    }
    std::istringstream ss(line);
    std::vector<double> row;
    double v = 0.0;
    while (ss >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

TEST_CASE("same seed gives the same bytes and another seed other bytes in any render order") {
  const auto a = render(short_spec(), 3);
  const auto b = render(short_spec(), 3);
  CHECK(a.bins8 == b.bins8);
  CHECK(a.stamp_ns == b.stamp_ns);
  const auto c = render(short_spec(WorldKind::Urban, 22), 3);
  CHECK(a.bins8 != c.bins8);
  // A renderer that has only rendered scan 3 produces the same bytes as one that rendered 0-3.
  auto seq = std::make_shared<const Sequence>(short_spec());
  ScanRenderer fresh(seq->world(), seq->sensor(), seq->noise_seed());
  cfear::datasets::OwnedScan d;
  fresh.render(seq->trajectory(), seq->scan_start_ns(3), d);
  CHECK(d.bins8 == a.bins8);
}

TEST_CASE("SimSource streams every scan once with ground truth at the reference time") {
  auto seq = std::make_shared<const Sequence>(short_spec(WorldKind::Suburban));
  SimSource src(seq);
  CHECK(src.size_hint() == seq->scan_count());
  CHECK(src.sensor().bins == 3360);
  cfear::datasets::OwnedScan scan;
  std::size_t n = 0;
  while (src.next(scan)) {
    const auto gt = seq->ground_truth(n);
    CHECK(gt.stamp_ns == cfear::reference_time_ns(scan.view()));
    const Pose p = seq->trajectory().pose_at(cfear::reference_time_ns(scan.view()));
    CHECK(gt.pose.x == p.x);
    CHECK(gt.pose.yaw == p.yaw);
    ++n;
  }
  CHECK(n == seq->scan_count());
  CHECK(n >= 8);
  CHECK_FALSE(src.next(scan));
}

TEST_CASE("an unknown sensor is rejected with its name") {
  SequenceSpec s = short_spec();
  s.sensor = "cts999";
  CHECK_THROWS_WITH(Sequence(s), Catch::Contains("cts999"));
}

TEST_CASE("Oxford PNG round trip keeps the 400 x (11 + bins) layout with stamps and ticks and flags and bins") {
  const auto scan = render(short_spec(), 2);
  const fs::path dir = temp_dir("png");
  const fs::path file = dir / "scan.png";
  write_oxford_png(file, scan);
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&img, file.c_str()) != 0);
  CHECK(img.width == 11 + scan.bins);
  CHECK(img.height == 400);
  img.format = PNG_FORMAT_GRAY;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr) != 0);
  for (std::uint32_t i = 0; i < 400; ++i) {
    const std::uint8_t* row = &px[i * img.width];
    std::uint64_t us = 0;
    for (int b = 7; b >= 0; --b) us = (us << 8) | row[b];
    REQUIRE(static_cast<std::int64_t>(us) * 1000 == scan.stamp_ns[i]);
    REQUIRE((row[8] | (row[9] << 8)) == scan.encoder_ticks[i]);
    REQUIRE(row[10] == 255);
    REQUIRE(std::memcmp(row + 11, &scan.bins8[i * scan.bins], scan.bins) == 0);
  }
  fs::remove_all(dir);
  CHECK_THROWS_WITH(write_oxford_png(dir / "missing" / "x.png", scan), Catch::Contains("missing"));
}

TEST_CASE("written sequence has Oxford relative rows that chain to the KITTI and TUM absolute poses") {
  SequenceSpec spec = short_spec(WorldKind::Parking);
  spec.duration_s = 4.0;
  auto seq = std::make_shared<const Sequence>(spec);
  const fs::path dir = temp_dir("seq");
  write_oxford_sequence(seq, dir);
  const auto stamps = read_numbers(dir / "radar.timestamps", ' ', false);
  const auto oxford = read_numbers(dir / "gt" / "radar_odometry.csv", ',', true);
  const auto kitti = read_numbers(dir / "gt" / "poses_kitti.txt", ' ', false);
  const auto tum = read_numbers(dir / "gt" / "poses_tum.txt", ' ', false);
  const std::size_t n = seq->scan_count();
  REQUIRE(stamps.size() == n);
  REQUIRE(kitti.size() == n);
  REQUIRE(tum.size() == n);
  REQUIRE(oxford.size() == n - 1);
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "radar")) pngs += e.path().extension() == ".png" ? 1U : 0U;
  CHECK(pngs == n);
  CHECK(fs::exists(dir / "radar" / (std::to_string(static_cast<std::int64_t>(stamps[0][0])) + ".png")));
  CHECK(kitti[0][3] == 0.0);
  CHECK(kitti[0][0] == 1.0);
  Pose chained;
  double path = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto& row = oxford[k - 1];
    REQUIRE(row.size() == 10);
    CHECK(row[0] == stamps[k][0]);      // source = later scan
    CHECK(row[1] == stamps[k - 1][0]);  // destination = earlier scan
    chained = compose(chained, Pose{row[2], -row[3], -row[7]});  // Oxford's y right, z down
    path += std::hypot(row[2], row[3]);
    const auto& K = kitti[k];
    REQUIRE(K.size() == 12);
    CHECK(chained.x == Approx(K[3]).margin(1e-6));
    CHECK(chained.y == Approx(K[7]).margin(1e-6));
    CHECK(std::atan2(K[4], K[0]) == Approx(chained.yaw).margin(1e-6));
    const auto& T = tum[k];
    CHECK(T[1] == Approx(K[3]).margin(1e-6));
    CHECK(T[2] == Approx(K[7]).margin(1e-6));
    CHECK(2.0 * std::atan2(T[6], T[7]) == Approx(wrap_angle(chained.yaw)).margin(1e-6));
    CHECK(T[0] * 1e9 == Approx(static_cast<double>(seq->ground_truth(k).stamp_ns)).margin(2000.0));
  }
  CHECK(path > 3.0);  // it moved (from standstill)
  // The dataset reader (Oxford's frame, mid-sweep stamps) gives back the TUM ground truth.
  const auto read_back = cfear::datasets::read_oxford_odometry(dir / "gt" / "radar_odometry.csv");
  REQUIRE(read_back.size() == n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& T = tum[k];
    CHECK(static_cast<double>(read_back.stamp_ns[k]) == Approx(T[0] * 1e9).margin(2000.0));
    CHECK(read_back.poses[k].translation().x() == Approx(T[1]).margin(1e-6));
    CHECK(read_back.poses[k].translation().y() == Approx(T[2]).margin(1e-6));
    const auto& R = read_back.poses[k].linear();
    CHECK(std::atan2(R(1, 0), R(0, 0)) == Approx(wrap_angle(2.0 * std::atan2(T[6], T[7]))).margin(1e-6));
  }
  fs::remove_all(dir);
}
