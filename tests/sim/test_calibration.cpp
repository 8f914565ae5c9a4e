// Simulated CIR204 urban scans against the real MulRan scan in ../shared/data/real (skipped
// when that folder is absent). The tolerances are the ones docs/simulator.md states.
#include <catch2/catch.hpp>

#include <memory>

#include "cfear/sim/scan_stats.hpp"
#include "cfear/sim/sequence.hpp"
#include "support/shared_data.hpp"

using namespace cfear::sim;

TEST_CASE("simulated intensity statistics are within tolerance of the real CIR204 scan") {
  const auto real_file = cfear::test::require_shared_data("mulran-cir204-scan-1564718976161407002.csv");
  const auto fft_file = cfear::test::require_shared_data("navtech-one-azimuth-fft.csv");
  const IntensityStats real = compute_stats(read_mulran_ray_csv(real_file));
  const IntensityStats fft = compute_stats(read_single_azimuth_csv(fft_file));
  REQUIRE(real.mean == Approx(10.0).margin(0.1));  // the README's numbers: right file, right parser
  REQUIRE(real.p99 == 69.0);

  SequenceSpec spec;
  spec.world = WorldKind::Urban;
  spec.sensor = "cir204";
  spec.seed = 1;
  spec.length_m = 300.0;
  auto seq = std::make_shared<const Sequence>(spec);
  ScanRenderer r(seq->world(), seq->sensor(), seq->noise_seed());
  StatsAccumulator acc;
  cfear::datasets::OwnedScan scan;
  for (std::size_t k = 40; k < seq->scan_count() && k < 200; k += 40) {
    r.render(seq->trajectory(), seq->scan_start_ns(k), scan);
    acc.add(scan.bins8.data(), scan.azimuths, scan.bins, scan.bins);
  }
  const IntensityStats sim = acc.result();
  INFO(format_comparison(real, sim, "real", "sim"));
  CHECK(sim.mean == Approx(real.mean).margin(2.0));
  CHECK(sim.median == Approx(real.median).margin(3.0));
  CHECK(sim.p99 == Approx(real.p99).margin(12.0));
  CHECK(sim.max == Approx(real.max).margin(25.0));
  CHECK(sim.frac_ge40 == Approx(real.frac_ge40).epsilon(0.5));   // within 50 %
  CHECK(sim.frac_ge60 == Approx(real.frac_ge60).epsilon(0.35));
  CHECK(sim.frac_ge80 == Approx(real.frac_ge80).epsilon(0.5));
  CHECK(sim.strong_per_azimuth == Approx(real.strong_per_azimuth).epsilon(0.35));
  CHECK(sim.far_median == Approx(real.far_median).margin(2.0));
  CHECK(sim.near_profile[0] == Approx(real.near_profile[0]).margin(4.0));
  CHECK(sim.near_profile[4] == Approx(real.near_profile[4]).margin(4.0));
  CHECK(sim.near_profile[8] < 10.0);
  // Peak shape: compared with both real sources (MulRan and Navtech's published azimuth).
  REQUIRE(fft.peaks >= 1);
  CHECK(sim.peak_width_bins == Approx(real.peak_width_bins).epsilon(0.25));
  CHECK(sim.peak_width_bins == Approx(fft.peak_width_bins).epsilon(0.35));
}
