// The intensity statistics, and the simulator calibrated against the real CIR204 scan.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cfear/sim/rng.hpp"
#include "cfear/sim/scan_stats.hpp"

using namespace cfear::sim;

TEST_CASE("statistics of a hand-made block") {
  PolarBlock b;
  b.azimuths = 2;
  b.bins = 100;
  b.data.assign(200, 0);
  for (std::uint32_t j = 0; j < 50; ++j) b.data[j] = 10;   // row 0: 50 x 10, then 50 x 0
  for (std::uint32_t j = 0; j < 10; ++j) b.data[100 + 40 + j] = 60;
  for (std::uint32_t j = 0; j < 5; ++j) b.data[100 + 60 + j] = 80;
  const IntensityStats s = compute_stats(b);
  CHECK(s.samples == 200);
  CHECK(s.mean == Approx((500.0 + 600.0 + 400.0) / 200.0));
  CHECK(s.median == 0.0);
  CHECK(s.max == 80.0);
  CHECK(s.frac_ge60 == Approx(15.0 / 200.0));
  CHECK(s.frac_ge80 == Approx(5.0 / 200.0));
  CHECK(s.strong_per_azimuth == Approx(7.5));
  CHECK(s.near_profile[0] == Approx(5.0));
}

TEST_CASE("peak width is measured 20 units below an isolated peak") {
  PolarBlock b;
  b.azimuths = 1;
  b.bins = 200;
  b.data.assign(200, 5);
  for (int d = -10; d <= 10; ++d) b.data[static_cast<std::size_t>(100 + d)] = static_cast<std::uint8_t>(100 - 4 * std::abs(d));
  const IntensityStats s = compute_stats(b);
  REQUIRE(s.peaks == 1);
  CHECK(s.peak_width_bins == Approx(10.0));  // 100 - 20 reached 5 bins either side
}

TEST_CASE("malformed CSV input names the file and line") {
  const auto file = std::filesystem::temp_directory_path() / "cfear-sim-bad.csv";
  {
    std::ofstream out(file);
    out << "1,0.5,9,1,3,4,5\n2,1.4,23,2,3,x,5\n";
  }
  CHECK_THROWS_WITH(read_mulran_ray_csv(file), Catch::Contains("cfear-sim-bad.csv:2"));
  {
    std::ofstream out(file);
    out << "1,0.5,9,1,3,4,5\n2,1.4,23,2,3,4\n";
  }
  CHECK_THROWS_WITH(read_mulran_ray_csv(file), Catch::Contains("expected 3 bins"));
  std::filesystem::remove(file);
  CHECK_THROWS_WITH(read_mulran_ray_csv(file), Catch::Contains("cannot open"));
}

TEST_CASE("fast_ln and the exponential variates are accurate enough") {
  for (float x = 1e-6F; x < 1e8F; x *= 1.37F) {
    CHECK(std::abs(fast_ln(x) - std::log(x)) < 2e-5F * std::max(1.0F, std::abs(std::log(x))));
  }
  Rng rng(5);
  double sum = 0.0;
  for (int i = 0; i < 200000; ++i) sum += static_cast<double>(rng.exponential_f());
  CHECK(sum / 200000.0 == Approx(1.0).epsilon(0.01));
}

TEST_CASE("four logarithms at a time are bit-identical to one at a time") {
  Rng a(9);
  Rng b(9);
  std::vector<float> batch(4099);  // not a multiple of four: the tail goes one at a time
  b.fill_exponential(batch.data(), batch.size());
  std::size_t differ = 0;
  for (const float x : batch) differ += x != a.exponential_f() ? 1U : 0U;
  CHECK(differ == 0);
  CHECK(a.next() == b.next());  // the same number of draws
  for (float x = 1e-7F; x < 1e9F; x *= 1.0007F) {
    const Float4 v = {x, 0.5F * x, 1.41421356F, 1.4142137F};
    const Float4 l = fast_ln4(v);
    for (int i = 0; i < 4; ++i) REQUIRE(l[i] == fast_ln(v[i]));
  }
}
