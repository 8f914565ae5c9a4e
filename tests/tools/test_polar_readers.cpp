// MulRan polar PNG, generic polar PNG and MulRan ray CSV readers.
#include <catch2/catch.hpp>

#include <numeric>
#include <sstream>

#include "cfear/datasets/png_image.hpp"
#include "cfear/datasets/sources.hpp"
#include "radar_fixtures.hpp"
#include "support/shared_data.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

namespace {

// value(row, col) = (row * 5 + col * 11) % 256
datasets::GrayImage pattern_image(std::uint32_t width, std::uint32_t height) {
  datasets::GrayImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(static_cast<std::size_t>(width) * height);
  for (std::uint32_t r = 0; r < height; ++r)
    for (std::uint32_t c = 0; c < width; ++c)
      image.pixels[static_cast<std::size_t>(r) * width + c] = static_cast<std::uint8_t>((r * 5 + c * 11) % 256);
  return image;
}

std::string ray_line(std::int64_t ns, int tick, int counter, int bins, int value) {
  std::ostringstream line;
  line << ns << ',' << tick * 360.0 / 5600.0 << ',' << tick << ',' << counter;
  for (int b = 0; b < bins; ++b) line << ',' << (value + b) % 200;
  return line.str();
}

}  // namespace

TEST_CASE("mulran polar reader rotates bin rows into azimuth rows and stamps from the names") {
  test::TempDir tmp;
  const auto dir = tmp / "sensor_data" / "radar" / "polar";
  std::filesystem::create_directories(dir);
  const std::int64_t stamp = 1564718976161407002;
  datasets::write_gray_png(dir / (std::to_string(stamp) + ".png"), pattern_image(400, 3360));
  datasets::write_gray_png(dir / (std::to_string(stamp + 250'000'000) + ".png"), pattern_image(400, 3360));

  auto source = datasets::open_mulran_polar(tmp.path());
  CHECK(source->sensor().bins == 3360);
  CHECK(source->sensor().azimuths == 400);
  CHECK(source->sensor().range_resolution_m == 0.0595238);
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  CHECK(scan.azimuths == 400);
  CHECK(scan.bins == 3360);
  // azimuth a, bin b came from image row b, column a
  for (const auto& [a, b] : {std::pair{0u, 0u}, std::pair{17u, 2000u}, std::pair{399u, 3359u}})
    CHECK(scan.bins8[static_cast<std::size_t>(a) * 3360 + b] == (b * 5 + a * 11) % 256);
  CHECK(scan.stamp_ns.back() == stamp);  // the name is the last azimuth's stamp
  CHECK(scan.stamp_ns.front() == stamp - 399 * 625'000);
  CHECK(scan.azimuth_rad[100] == Approx(std::numbers::pi / 2));
  CHECK(scan.scan_stamp_ns == stamp);
  REQUIRE(source->next(scan));
  CHECK_FALSE(source->next(scan));
}

TEST_CASE("mulran polar reader rejects an image of the wrong size") {
  test::TempDir tmp;
  datasets::write_gray_png(tmp / "1564718976161407002.png", pattern_image(400, 3000));
  auto source = datasets::open_mulran_polar(tmp.path());
  datasets::OwnedScan scan;
  CHECK_THROWS_WITH(source->next(scan), Contains("1564718976161407002.png") && Contains("3000 range bins") &&
                                            Contains("expected 3360"));
}

TEST_CASE("generic polar reader takes geometry and stamps from options and a times file") {
  test::TempDir tmp;
  std::filesystem::create_directories(tmp / "scans");
  for (const char* name : {"frame_000001.png", "frame_000002.png", "frame_000003.png"})
    datasets::write_gray_png(tmp / "scans" / name, pattern_image(576, 400));
  datasets::PolarPngOptions options;
  options.rows_are_azimuths = true;
  options.range_resolution_m = 0.17361;
  options.timestamps = tmp / "stamps.txt";

  SECTION("stamps in seconds") {
    test::write_text(tmp / "stamps.txt", "1574859771.744660272\n1574859772.000000000\n1574859772.25\n");
    auto source = datasets::open_polar_png(tmp / "scans", options);
    CHECK(source->sensor().bins == 576);
    CHECK(source->sensor().azimuths == 400);
    datasets::OwnedScan scan;
    REQUIRE(source->next(scan));
    CHECK(scan.stamp_ns.front() == 1574859771'744660272);
    CHECK(scan.stamp_ns[1] == 1574859771'744660272 + 625'000);
    CHECK(scan.range_resolution_m == 0.17361);
    CHECK(scan.bins8[3 * 576 + 7] == (3 * 5 + 7 * 11) % 256);
    REQUIRE(source->next(scan));
    REQUIRE(source->next(scan));
    CHECK(scan.stamp_ns.front() == 1574859772'250000000);
  }
  SECTION("too few stamps") {
    test::write_text(tmp / "stamps.txt", "1.0\n2.0\n");
    CHECK_THROWS_WITH(datasets::open_polar_png(tmp / "scans", options), Contains("2 stamps for 3 PNG files"));
  }
  SECTION("stamps going backwards") {
    test::write_text(tmp / "stamps.txt", "1.0\n3.0\n2.0\n");
    CHECK_THROWS_WITH(datasets::open_polar_png(tmp / "scans", options),
                      Contains("stamps.txt") && Contains("not strictly increasing at entry 3"));
  }
  SECTION("a bad stamp token") {
    test::write_text(tmp / "stamps.txt", "1.0\nsoon\n2.0\n");
    CHECK_THROWS_WITH(datasets::open_polar_png(tmp / "scans", options), Contains("stamps.txt:2"));
  }
  SECTION("file names without a times file") {
    options.timestamps.clear();
    CHECK_THROWS_WITH(datasets::open_polar_png(tmp / "scans", options),
                      Contains("frame_000001.png") && Contains("not a timestamp"));
  }
  SECTION("expected azimuth count") {
    test::write_text(tmp / "stamps.txt", "1.0\n2.0\n3.0\n");
    options.azimuths = 399;
    auto source = datasets::open_polar_png(tmp / "scans", options);
    datasets::OwnedScan scan;
    CHECK_THROWS_WITH(source->next(scan), Contains("400 azimuths, expected 399"));
  }
}

TEST_CASE("mulran ray reader splits rotations at the encoder wrap and checks every line") {
  test::TempDir tmp;
  std::string text;
  std::int64_t ns = 1'000'000'000'000'000'000;
  int counter = 0;
  for (int turn = 0; turn < 2; ++turn)
    for (int tick = 9; tick < 5600; tick += 14) text += ray_line(ns += 625'000, tick, counter++, 20, turn) + "\n";
  test::write_text(tmp / "rays.csv", text);

  datasets::MulranRayOptions options;
  options.bins = 20;
  auto source = datasets::open_mulran_ray(tmp / "rays.csv", options);
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  CHECK(scan.azimuths == 400);
  CHECK(scan.encoder_ticks.front() == 9);
  CHECK(scan.encoder_ticks.back() == 5595);
  CHECK(scan.bins8[0] == 0);
  REQUIRE(source->next(scan));
  CHECK(scan.bins8[0] == 1);
  CHECK(scan.scan_stamp_ns == ns);
  CHECK_FALSE(source->next(scan));

  SECTION("a bin out of range names the line") {
    test::write_text(tmp / "bad.csv", ray_line(5, 9, 0, 20, 0) + "\n" + ray_line(6, 23, 1, 19, 0) + ",300\n");
    CHECK_THROWS_WITH(datasets::open_mulran_ray(tmp / "bad.csv", options),
                      Contains("bad.csv:2") && Contains("bin 19") && Contains("300"));
  }
  SECTION("a short line") {
    test::write_text(tmp / "bad.csv", ray_line(5, 9, 0, 10, 0) + "\n");
    CHECK_THROWS_WITH(datasets::open_mulran_ray(tmp / "bad.csv", options),
                      Contains("bad.csv:1") && Contains("10 bins, expected 20"));
  }
  SECTION("time going backwards") {
    test::write_text(tmp / "bad.csv", ray_line(6, 9, 0, 20, 0) + "\n" + ray_line(5, 23, 1, 20, 0) + "\n");
    CHECK_THROWS_WITH(datasets::open_mulran_ray(tmp / "bad.csv", options),
                      Contains("bad.csv:2") && Contains("not after"));
  }
  SECTION("missing file") {
    CHECK_THROWS_WITH(datasets::open_mulran_ray(tmp / "absent.csv", options), Contains("absent.csv"));
  }
}

TEST_CASE("mulran ray reader reads the real CIR204 scan") {
  const auto file = test::require_shared_data("mulran-cir204-scan-1564718976161407002.csv");
  auto source = datasets::open_mulran_ray(file);
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  CHECK(scan.azimuths == 400);
  CHECK(scan.bins == 3360);
  CHECK(scan.encoder_ticks.front() == 9);
  CHECK(scan.encoder_ticks.back() == 5595);
  CHECK(scan.scan_stamp_ns == 1564718976161407002);
  CHECK(static_cast<double>(scan.stamp_ns.back() - scan.stamp_ns.front()) * 1e-6 == Approx(249.77).margin(0.01));
  const double mean = std::accumulate(scan.bins8.begin(), scan.bins8.end(), 0.0) / static_cast<double>(scan.bins8.size());
  CHECK(mean == Approx(10.0).margin(0.05));  // README: mean 10.0
  CHECK(scan.azimuth_rad.front() == Approx(9.0 / 5600.0 * 2.0 * std::numbers::pi));
  CHECK_FALSE(source->next(scan));
}
