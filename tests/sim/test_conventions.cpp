// Pins the scan conventions the estimator relies on (core/include/cfear/scan.hpp): row angle =
// encoder ticks * 2pi / encoder size, counter-clockwise positive, x forward, bin j centred at
// offset + res * (j + 0.5), reference time = first + (last - first) / 2. A 0.9 deg (one row)
// disagreement costs ~1.6 % drift, so the tolerances here are well under one row.
#include <catch2/catch.hpp>

#include <cmath>

#include "cfear/scan.hpp"
#include "sim_test_helpers.hpp"

using namespace cfear::sim;
using namespace cfear::sim::test;

namespace {

struct Peak {
  double angle_rad;  // intensity-weighted mean row angle around the strongest row
  double bin;        // intensity-weighted mean bin around the strongest bin of that row
  std::uint32_t row;
};

double circular_distance(double a, double b) { return std::abs(wrap_angle(a - b)); }

Peak find_peak(const cfear::datasets::OwnedScan& scan) {
  std::uint32_t best_row = 0;
  std::uint32_t best_bin = 0;
  int best = -1;
  for (std::uint32_t i = 0; i < scan.azimuths; ++i) {
    for (std::uint32_t j = 0; j < scan.bins; ++j) {
      const int v = scan.bins8[i * scan.bins + j];
      if (v > best) {
        best = v;
        best_row = i;
        best_bin = j;
      }
    }
  }
  // Weighted over the rows / bins within 3 rows / 8 bins, in linear power (units are log).
  double wsum = 0.0;
  double asum = 0.0;
  for (int d = -3; d <= 3; ++d) {
    const auto i = static_cast<std::uint32_t>((static_cast<int>(best_row) + d + 400) % 400);
    const double w = std::exp(scan.bins8[i * scan.bins + best_bin] / 8.5);
    wsum += w;
    asum += w * wrap_angle(scan.azimuth_rad[i] - scan.azimuth_rad[best_row]);
  }
  const double angle = scan.azimuth_rad[best_row] + asum / wsum;
  wsum = 0.0;
  double bsum = 0.0;
  for (int d = -8; d <= 8; ++d) {
    const auto j = static_cast<std::uint32_t>(static_cast<int>(best_bin) + d);
    const double w = std::exp(scan.bins8[best_row * scan.bins + j] / 8.5);
    wsum += w;
    bsum += w * j;
  }
  return {angle, bsum / wsum, best_row};
}

cfear::datasets::OwnedScan render_pole(double bearing_rad, std::uint32_t bin, bool clockwise) {
  World w = empty_world();
  SensorModel s = clean_sensor();
  s.clockwise = clockwise;
  const double r = s.info.range_resolution_m * (bin + 0.5);  // front face exactly at bin's centre
  const double radius = 0.05;
  add_circle(w.primitives, {(r + radius) * std::cos(bearing_rad), (r + radius) * std::sin(bearing_rad)}, radius,
             materials::pole);
  const Trajectory traj = constant_speed(w, 0.0, 2.0);
  ScanRenderer renderer(w, s, 7);
  cfear::datasets::OwnedScan scan;
  renderer.render(traj, kStart, scan);
  return scan;
}

}  // namespace

TEST_CASE("a point target appears at its bearing (CCW and x forward) and at its range bin") {
  for (const double bearing_deg : {0.0, 30.0, 90.0, 123.4, 200.0, 271.0, 359.0}) {
    const std::uint32_t bin = 700;
    const auto scan = render_pole(deg2rad(bearing_deg), bin, false);
    const Peak p = find_peak(scan);
    INFO("bearing " << bearing_deg << " deg, peak row " << p.row << " angle " << rad2deg(p.angle_rad));
    CHECK(rad2deg(circular_distance(p.angle_rad, deg2rad(bearing_deg))) < 0.25);
    CHECK(std::abs(p.bin - bin) < 0.3);
    // Row angle is exactly ticks * 2 pi / encoder size.
    CHECK(scan.azimuth_rad[p.row] == cfear::encoder_to_radians(scan.encoder_ticks[p.row], 5600));
  }
}

TEST_CASE("a clockwise sensor reports a target left of it at a negative row angle") {
  const auto scan = render_pole(deg2rad(30.0), 900, true);
  const Peak p = find_peak(scan);
  CHECK(rad2deg(circular_distance(p.angle_rad, deg2rad(-30.0))) < 0.25);
  CHECK(rad2deg(circular_distance(p.angle_rad, deg2rad(30.0))) > 50.0);
}

TEST_CASE("the peak-bin check can fail when a target is half a bin further") {
  World w = empty_world();
  const SensorModel s = clean_sensor();
  const double r = s.info.range_resolution_m * (800 + 0.5 + 0.5);
  add_circle(w.primitives, {r + 0.05, 0.0}, 0.05, materials::pole);
  ScanRenderer renderer(w, s, 7);
  cfear::datasets::OwnedScan scan;
  renderer.render(constant_speed(w, 0.0, 2.0), kStart, scan);
  CHECK(std::abs(find_peak(scan).bin - 800.0) > 0.3);
}

TEST_CASE("azimuth stamps and ticks and the reference time follow the documented layout") {
  const SensorModel s = *sensor_preset("cts350x");
  CHECK(s.info.bins == 3768);
  CHECK(s.info.range_resolution_m == Approx(0.0438));
  CHECK(s.info.encoder_size == 5600);
  CHECK(azimuth_stamp_ns(s, kStart, 0) == kStart);
  CHECK(azimuth_stamp_ns(s, kStart, 1) - azimuth_stamp_ns(s, kStart, 0) == 625'000);
  CHECK(azimuth_ticks(s, 0) == 0);
  CHECK(azimuth_ticks(s, 1) == 14);
  CHECK(azimuth_ticks(s, 399) == 5586);
  World w = empty_world();
  ScanRenderer renderer(w, s, 1);
  cfear::datasets::OwnedScan scan;
  renderer.render(constant_speed(w, 5.0, 2.0), kStart, scan);
  CHECK(cfear::reference_time_ns(scan.view()) == scan_reference_ns(s, kStart));
  CHECK(scan_reference_ns(s, kStart) == kStart + 399 * 625'000 / 2);
  const auto cir = *sensor_preset("cir204");
  CHECK(cir.info.bins == 3360);
  CHECK(cir.info.range_resolution_m == Approx(0.0595238));
  CHECK_FALSE(sensor_preset("cts351").has_value());
}
