// Oxford and Boreas readers on fixture folders written here, including every malformed case.
#include <catch2/catch.hpp>

#include <png.h>

#include <cstring>

#include "cfear/datasets/png_image.hpp"
#include "cfear/datasets/sources.hpp"
#include "radar_fixtures.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using Catch::Matchers::Contains;

namespace {

constexpr std::int64_t kStart = 1547131046'353776'000;  // ns, whole µs

std::vector<datasets::OwnedScan> three_scans(std::uint32_t bins = 60) {
  std::vector<datasets::OwnedScan> scans;
  for (int i = 0; i < 3; ++i) scans.push_back(test::patterned_scan(400, bins, kStart + i * 250'000'000LL));
  return scans;
}

}  // namespace

TEST_CASE("oxford reader returns the scans written in the Oxford PNG layout") {
  test::TempDir tmp;
  auto scans = three_scans();
  scans[1].valid[5] = 0;
  test::write_oxford_folder(tmp.path(), scans);

  auto source = datasets::open_oxford(tmp.path());
  CHECK(source->size_hint() == 3);
  CHECK(source->sensor().bins == 60);
  CHECK(source->sensor().azimuths == 400);
  CHECK(source->sensor().clockwise);
  CHECK(source->sensor().range_resolution_m == 0.0438);
  datasets::OwnedScan scan;
  for (int i = 0; i < 3; ++i) {
    REQUIRE(source->next(scan));
    const auto& expected = scans[static_cast<std::size_t>(i)];
    CHECK(scan.azimuths == 400);
    CHECK(scan.bins == 60);
    CHECK(scan.bins8 == expected.bins8);
    CHECK(scan.encoder_ticks == expected.encoder_ticks);
    CHECK(scan.stamp_ns == expected.stamp_ns);
    CHECK(scan.valid == expected.valid);
    CHECK(scan.scan_stamp_ns == expected.scan_stamp_ns);
    CHECK(scan.azimuth_rad[100] == Approx(2.0 * std::numbers::pi * 1400.0 / 5600.0));
    const auto view = scan.view();
    CHECK(view.bins8[399 * 60 + 59] == expected.bins8.back());
  }
  CHECK_FALSE(source->next(scan));
}

TEST_CASE("oxford reader accepts the radar/ folder itself and skips scans flagged invalid") {
  test::TempDir tmp;
  test::write_oxford_folder(tmp.path(), three_scans());
  test::write_text(tmp / "radar.timestamps", std::to_string((kStart) / 1000) + " 1\n" +
                                                 std::to_string((kStart + 250'000'000) / 1000) + " 0\n" +
                                                 std::to_string((kStart + 500'000'000) / 1000) + " 1\n");
  auto source = datasets::open_oxford(tmp / "radar");
  CHECK(source->size_hint() == 2);
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  REQUIRE(source->next(scan));
  CHECK(scan.scan_stamp_ns == kStart + 500'000'000);
}

TEST_CASE("oxford reader names the problem for malformed folders") {
  test::TempDir tmp;
  datasets::OwnedScan scan;

  SECTION("missing folder") {
    CHECK_THROWS_WITH(datasets::open_oxford(tmp / "nope"), Contains("nope") && Contains("no such folder"));
  }
  SECTION("missing radar.timestamps") {
    std::filesystem::create_directories(tmp / "radar");
    CHECK_THROWS_WITH(datasets::open_oxford(tmp.path()), Contains("no radar.timestamps"));
  }
  SECTION("listed PNG missing") {
    test::write_oxford_folder(tmp.path(), three_scans());
    std::filesystem::remove(tmp / "radar" / (std::to_string((kStart + 250'000'000) / 1000) + ".png"));
    CHECK_THROWS_WITH(datasets::open_oxford(tmp.path()),
                      Contains(std::to_string((kStart + 250'000'000) / 1000) + ".png") && Contains("missing") &&
                          Contains("radar.timestamps:2"));
  }
  SECTION("non-monotonic radar.timestamps") {
    test::write_oxford_folder(tmp.path(), three_scans());
    test::write_text(tmp / "radar.timestamps", std::to_string((kStart + 250'000'000) / 1000) + " 1\n" +
                                                   std::to_string(kStart / 1000) + " 1\n");
    CHECK_THROWS_WITH(datasets::open_oxford(tmp.path()),
                      Contains("radar.timestamps:2") && Contains("not after the previous"));
  }
  SECTION("malformed radar.timestamps line") {
    test::write_oxford_folder(tmp.path(), three_scans());
    test::write_text(tmp / "radar.timestamps", "12x34 1\n");
    CHECK_THROWS_WITH(datasets::open_oxford(tmp.path()), Contains("radar.timestamps:1") && Contains("expected"));
  }
  SECTION("truncated PNG") {
    test::write_oxford_folder(tmp.path(), three_scans());
    const auto file = tmp / "radar" / (std::to_string(kStart / 1000) + ".png");
    std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
    auto source = datasets::open_oxford(tmp.path());
    CHECK_THROWS_WITH(source->next(scan), Contains(file.string()) && Contains("truncated"));
    REQUIRE(source->next(scan));  // the bad scan is behind us: the caller may skip it
    CHECK(scan.scan_stamp_ns == kStart + 250'000'000);
  }
  SECTION("not a PNG at all") {
    test::write_oxford_folder(tmp.path(), three_scans());
    const auto file = tmp / "radar" / (std::to_string(kStart / 1000) + ".png");
    test::write_text(file, "this is not an image");
    CHECK_THROWS_WITH(datasets::open_oxford(tmp.path()), Contains(file.string()) && Contains("unreadable PNG"));
  }
  SECTION("wrong width for the expected bin count") {
    test::write_oxford_folder(tmp.path(), three_scans());
    datasets::OxfordOptions options;
    options.bins = 3768;
    auto source = datasets::open_oxford(tmp.path(), options);
    CHECK_THROWS_WITH(source->next(scan), Contains("wrong width 71") && Contains("3779"));
  }
  SECTION("a later scan with another width") {
    auto scans = three_scans();
    scans[2] = test::patterned_scan(400, 50, kStart + 500'000'000);
    test::write_oxford_folder(tmp.path(), scans);
    auto source = datasets::open_oxford(tmp.path());
    REQUIRE(source->next(scan));
    REQUIRE(source->next(scan));
    CHECK_THROWS_WITH(source->next(scan), Contains("wrong width 61"));
  }
  SECTION("azimuth stamps going backwards inside a scan") {
    auto scans = three_scans();
    scans[0].stamp_ns[10] = scans[0].stamp_ns[9] - 1000;
    test::write_oxford_folder(tmp.path(), scans);
    auto source = datasets::open_oxford(tmp.path());
    CHECK_THROWS_WITH(source->next(scan), Contains("row 10") && Contains("backwards"));
  }
  SECTION("encoder tick beyond the encoder size") {
    auto scans = three_scans();
    scans[0].encoder_ticks[3] = 6000;
    test::write_oxford_folder(tmp.path(), scans);
    auto source = datasets::open_oxford(tmp.path());
    CHECK_THROWS_WITH(source->next(scan), Contains("encoder tick 6000"));
  }
  SECTION("colour PNG") {
    test::write_oxford_folder(tmp.path(), three_scans());
    const auto file = tmp / "radar" / (std::to_string(kStart / 1000) + ".png");
    png_image image;
    std::memset(&image, 0, sizeof(image));
    image.version = PNG_IMAGE_VERSION;
    image.width = 71;
    image.height = 400;
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> rgb(71 * 400 * 3, 9);
    REQUIRE(png_image_write_to_file(&image, file.c_str(), 0, rgb.data(), 0, nullptr) != 0);
    auto source = datasets::open_oxford(tmp.path());
    CHECK_THROWS_WITH(source->next(scan), Contains(file.string()) && Contains("colour"));
  }
}

TEST_CASE("boreas reader switches range resolution by date and applies the range offset") {
  test::TempDir tmp;
  const std::int64_t before = datasets::kBoreasResolutionSwitchNs - 1'000'000'000;
  const std::int64_t after = datasets::kBoreasResolutionSwitchNs + 1'000'000'000;
  std::filesystem::create_directories(tmp / "radar");
  for (const auto stamp : {before, after})
    datasets::write_navtech_png(tmp / "radar" / (std::to_string(stamp / 1000) + ".png"),
                                test::patterned_scan(400, 3360, stamp));
  auto source = datasets::open_boreas(tmp.path());
  CHECK(source->sensor().bins == 3360);
  CHECK(source->sensor().range_resolution_m == 0.0596);
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  CHECK(scan.range_resolution_m == 0.0596);
  CHECK(scan.range_offset_m == -0.31);
  CHECK(scan.scan_stamp_ns == before);
  REQUIRE(source->next(scan));
  CHECK(scan.range_resolution_m == 0.04381);
  CHECK(scan.range_offset_m == -0.31);
  CHECK_FALSE(source->next(scan));

  SECTION("a Boreas PNG with the wrong bin count is rejected") {
    datasets::write_navtech_png(tmp / "radar" / (std::to_string(after / 1000 + 250000) + ".png"),
                                test::patterned_scan(400, 3768, after + 250'000'000));
    auto bad = datasets::open_boreas(tmp.path());
    REQUIRE(bad->next(scan));
    REQUIRE(bad->next(scan));
    CHECK_THROWS_WITH(bad->next(scan), Contains("wrong width 3779"));
  }
  SECTION("a file name that is not a timestamp is rejected") {
    test::write_text(tmp / "radar" / "notes.png", "x");
    CHECK_THROWS_WITH(datasets::open_boreas(tmp.path()), Contains("notes.png") && Contains("not an integer"));
  }
}

TEST_CASE("oxford reader applies the simulator's sequence.txt unless options say otherwise") {
  test::TempDir tmp;
  test::write_oxford_folder(tmp.path(), three_scans());
  test::write_text(tmp / "sequence.txt", "world urban\nsensor cir204\nclockwise 0\nrange_resolution_m 0.0596\nbins 60\n");
  auto source = datasets::open_oxford(tmp.path());
  CHECK_FALSE(source->sensor().clockwise);
  CHECK(source->sensor().range_resolution_m == 0.0596);
  CHECK_THAT(source->sensor().model, Contains("CIR204"));
  datasets::OwnedScan scan;
  REQUIRE(source->next(scan));
  CHECK(scan.range_resolution_m == 0.0596);

  datasets::OxfordOptions options;
  options.clockwise = true;
  options.range_resolution_m = 0.05;
  auto overridden = datasets::open_oxford(tmp.path(), options);
  CHECK(overridden->sensor().clockwise);
  CHECK(overridden->sensor().range_resolution_m == 0.05);

  SECTION("a sequence.txt whose bin count disagrees with the PNGs") {
    test::write_text(tmp / "sequence.txt", "bins 3768\n");
    auto mismatched = datasets::open_oxford(tmp.path());
    CHECK_THROWS_WITH(mismatched->next(scan), Contains("wrong width 71"));
  }
}
