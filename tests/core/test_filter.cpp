// k-strongest filter on hand-built azimuths: exact expectations.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "cfear/filter.hpp"

using namespace cfear;

namespace {

struct Rows {
  std::vector<std::uint8_t> bins8;
  std::vector<std::uint16_t> bins16;
  std::vector<double> angles;
  std::vector<std::int64_t> stamps;
  PolarScanView view(std::uint32_t azimuths, std::uint32_t bins, bool wide) {
    angles.resize(azimuths);
    stamps.resize(azimuths);
    for (std::uint32_t a = 0; a < azimuths; ++a) {
      angles[a] = 0.1 * a;
      stamps[a] = 1000 + 10 * a;
    }
    PolarScanView v;
    v.azimuth_count = azimuths;
    v.bin_count = bins;
    v.row_stride = bins;
    v.depth = wide ? BinDepth::U16 : BinDepth::U8;
    v.bins8 = bins8.data();
    v.bins16 = bins16.data();
    v.azimuth_rad = angles.data();
    v.stamp_ns = stamps.data();
    v.range_resolution_m = 1.0;
    v.range_offset_m = 0.0;
    return v;
  }
};

std::vector<std::uint32_t> bins_of(std::span<const PolarPoint> pts, std::uint32_t azimuth) {
  std::vector<std::uint32_t> out;
  for (const auto& p : pts) {
    if (p.azimuth == azimuth) out.push_back(static_cast<std::uint32_t>(p.range_m - 0.5));
  }
  return out;
}

}  // namespace

TEST_CASE("filter keeps the k strongest bins at or above z_min", "[filter]") {
  Rows rows;
  rows.bins8.assign(2 * 100, 5);
  // Row 0: values at bins 10..15 and one below threshold.
  const std::uint8_t vals[] = {70, 90, 60, 120, 59, 80};
  for (std::uint32_t i = 0; i < 6; ++i) rows.bins8[10 + i] = vals[i];
  rows.bins8[100 + 50] = 200;  // row 1: one strong bin
  const PolarScanView v = rows.view(2, 100, false);
  KStrongestFilter f(100);
  std::vector<PolarPoint> out(64);
  FilterParams p;
  p.k = 3;
  p.z_min = 60;
  p.min_range_m = 0.0;
  p.max_range_m = 1000.0;
  const auto n = f.run(v, p, out);
  REQUIRE(n == 4);
  const std::span<const PolarPoint> pts(out.data(), n);
  CHECK(bins_of(pts, 0) == std::vector<std::uint32_t>{11, 13, 15});  // 90, 120, 80
  CHECK(bins_of(pts, 1) == std::vector<std::uint32_t>{50});
  CHECK(out[0].intensity == 90.0F);
  CHECK(out[0].range_m == Approx(11.5));
  CHECK(out[0].angle_rad == 0.0);
  CHECK(out[0].stamp_ns == 1000);
  CHECK(out[3].angle_rad == Approx(0.1));
  CHECK(out[3].stamp_ns == 1010);
  CHECK_FALSE(f.truncated());

  p.k = 12;  // more slots than candidates: all >= z_min kept, 59 dropped, 60 kept
  const auto m = f.run(v, p, out);
  CHECK(m == 6);
  CHECK(bins_of({out.data(), m}, 0) == std::vector<std::uint32_t>{10, 11, 12, 13, 15});
}

TEST_CASE("filter gates range before choosing the k strongest", "[filter]") {
  Rows rows;
  rows.bins8.assign(200, 0);
  rows.bins8[1] = 250;  // near-range leakage, r = 1.5 m
  rows.bins8[2] = 250;  // r = 2.5 m: exactly at min_range, kept
  rows.bins8[40] = 100;
  rows.bins8[41] = 100;
  rows.bins8[150] = 240;  // r = 150.5 m: beyond max_range
  const PolarScanView v = rows.view(1, 200, false);
  KStrongestFilter f(200);
  std::vector<PolarPoint> out(16);
  FilterParams p;
  p.k = 2;
  p.z_min = 60;
  p.min_range_m = 2.5;
  p.max_range_m = 150.0;
  const auto n = f.run(v, p, out);
  // With the gate after selection the two leakage/far bins would take both slots.
  CHECK(bins_of({out.data(), n}, 0) == std::vector<std::uint32_t>{2, 40});
  p.min_range_m = 2.6;
  const auto m = f.run(v, p, out);
  CHECK(bins_of({out.data(), m}, 0) == std::vector<std::uint32_t>{40, 41});
}

TEST_CASE("filter range gate honours resolution and offset", "[filter]") {
  PolarScanView v;
  v.bin_count = 100;
  v.range_resolution_m = 0.5;
  v.range_offset_m = -0.25;
  // r(j) = -0.25 + 0.5 (j + 0.5) = 0.5 j
  const BinRange g = gated_bins(v, 2.0, 10.0);
  CHECK(g.first == 4);
  CHECK(g.last == 21);
  const BinRange none = gated_bins(v, 60.0, 70.0);
  CHECK(none.first == none.last);
}

TEST_CASE("filter handles 16-bit bins and ties deterministically", "[filter]") {
  Rows rows;
  rows.bins16.assign(300, 10);
  rows.bins16[100] = 1000;
  rows.bins16[200] = 1000;
  rows.bins16[250] = 999;
  rows.bins16[280] = 300;  // over an 8-bit range
  const PolarScanView v = rows.view(1, 300, true);
  KStrongestFilter f(300);
  std::vector<PolarPoint> out(8);
  FilterParams p;
  p.k = 2;
  p.z_min = 260;
  p.min_range_m = 0.0;
  p.max_range_m = 1e4;
  const auto n = f.run(v, p, out);
  REQUIRE(n == 2);
  CHECK(bins_of({out.data(), n}, 0) == std::vector<std::uint32_t>{100, 200});
  CHECK(out[0].intensity == 1000.0F);
}

TEST_CASE("filter stops at the output capacity and says so", "[filter]") {
  Rows rows;
  rows.bins8.assign(4 * 64, 200);
  const PolarScanView v = rows.view(4, 64, false);
  KStrongestFilter f(64);
  std::vector<PolarPoint> out(10);
  FilterParams p;
  p.k = 4;
  p.z_min = 60;
  p.min_range_m = 0.0;
  p.max_range_m = 1e4;
  CHECK(f.run(v, p, out) == 10);
  CHECK(f.truncated());
  std::vector<PolarPoint> big(16);
  CHECK(f.run(v, p, big) == 16);
  CHECK_FALSE(f.truncated());
  // saturated rows: ties resolved towards the nearest bins
  CHECK(bins_of({big.data(), 16}, 2) == std::vector<std::uint32_t>{0, 1, 2, 3});
}

TEST_CASE("filter with z_min above the bin range keeps nothing", "[filter]") {
  Rows rows;
  rows.bins8.assign(64, 255);
  const PolarScanView v = rows.view(1, 64, false);
  KStrongestFilter f(64);
  std::vector<PolarPoint> out(8);
  FilterParams p;
  p.z_min = 256;
  p.min_range_m = 0.0;
  CHECK(f.run(v, p, out) == 0);
}

TEST_CASE("filter equals a brute-force k-strongest selection on random rows", "[filter]") {
  // Reference: per azimuth, the gated bins >= ceil(z_min), ordered by intensity (nearer bin
  // first on ties), the first k of them, in bin order.
  std::uint64_t state = 12345;
  const auto next = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state >> 33);
  };
  // Dense rows (a quarter of the bins strong) and sparse ones like real scans (one in 60, so
  // most 64-byte blocks hold none and a strong bin falls at every place in a block).
  for (const std::uint32_t strong_one_in : {4U, 60U}) {
    for (const bool wide : {false, true}) {
      for (int round = 0; round < 20; ++round) {
        const std::uint32_t azimuths = 3;
        const std::uint32_t bins = 37 + next() % (strong_one_in == 4 ? 200 : 700);  // not a multiple of the vector width
        Rows rows;
        rows.bins8.resize(static_cast<std::size_t>(azimuths) * bins);
        rows.bins16.resize(rows.bins8.size());
        for (std::size_t i = 0; i < rows.bins8.size(); ++i) {
          // Few distinct values, so ties are common.
          const std::uint32_t v = next() % strong_one_in == 0 ? 50 + 10 * (next() % 8) : next() % 40;
          rows.bins8[i] = static_cast<std::uint8_t>(v);
          rows.bins16[i] = static_cast<std::uint16_t>(wide ? v * 37 : v);
        }
        const PolarScanView view = rows.view(azimuths, bins, wide);
        FilterParams p;
        p.k = 1 + next() % 12;
        p.z_min = (wide ? 37.0 : 1.0) * (40 + next() % 40);
        p.min_range_m = static_cast<double>(next() % 10);
        p.max_range_m = static_cast<double>(bins - next() % 10);
        KStrongestFilter f(bins);
        std::vector<PolarPoint> out(azimuths * bins);
        const auto n = f.run(view, p, out);
        const BinRange gate = gated_bins(view, p.min_range_m, p.max_range_m);
        std::size_t expected_total = 0;
        for (std::uint32_t a = 0; a < azimuths; ++a) {
          std::vector<std::pair<std::uint32_t, std::uint32_t>> cand;  // (value, bin)
          for (std::uint32_t j = gate.first; j < gate.last; ++j) {
            const std::uint32_t v = wide ? rows.bins16[a * bins + j] : rows.bins8[a * bins + j];
            if (v >= std::ceil(p.z_min)) cand.emplace_back(v, j);
          }
          std::stable_sort(cand.begin(), cand.end(), [](const auto& l, const auto& r) { return l.first > r.first; });
          if (cand.size() > p.k) cand.resize(p.k);
          std::vector<std::uint32_t> expected;
          for (const auto& c : cand) expected.push_back(c.second);
          std::sort(expected.begin(), expected.end());
          INFO("wide " << wide << " round " << round << " azimuth " << a << " k " << p.k << " z_min " << p.z_min);
          CHECK(bins_of({out.data(), n}, a) == expected);
          expected_total += expected.size();
        }
        CHECK(n == expected_total);
      }
    }
  }
}
