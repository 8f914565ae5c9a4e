// Scan assembly: wrap, gaps, duplicates, out-of-order, late packets, sweep-counter resets;
// and the estimator reset rule shared by cfeard and replay.
#include <catch2/catch.hpp>

#include <vector>

#include "cfear/assembly/reset_rule.hpp"
#include "cfear/assembly/scan_assembler.hpp"

using namespace cfear::assembly;

namespace {
constexpr std::uint32_t kAz = 400, kBins = 64, kEnc = 5600;

struct Feeder {
  ScanAssembler assembler{kAz, kBins, 0.05};
  std::vector<std::uint8_t> bins = std::vector<std::uint8_t>(kBins);
  std::uint16_t sweep = 1000;
  std::vector<AssembledScan> out;

  Feeder() { collect(assembler.set_geometry({kAz, kBins, kEnc, 0.0438, 0.0, 4.0})); }
  void collect(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(assembler.finished(i));
  }
  // Azimuth `index` of rotation `rot`; bins carry (index, rotation) so rows can be checked.
  void azimuth(std::uint32_t index, std::uint32_t rot = 0, std::uint32_t dropped_before = 0) {
    AzimuthPacket s;
    s.sweep_counter = sweep++;
    s.encoder_ticks = static_cast<std::uint16_t>(index * (kEnc / kAz));
    s.bin_count = kBins;
    s.dropped_before = dropped_before;
    s.stamp_ns = 1'000'000'000LL * (rot + 1) + index * 625'000LL;
    s.recv_ns = s.stamp_ns;
    bins[0] = static_cast<std::uint8_t>(index % 256);
    bins[1] = static_cast<std::uint8_t>(rot);
    s.bins = bins.data();
    collect(assembler.add(s));
  }
  // `lost` packets the rx ring dropped (the radar's counter moved on), then azimuth `index`.
  void after_loss(std::uint32_t lost, std::uint32_t index, std::uint32_t rot) {
    sweep = static_cast<std::uint16_t>(sweep + lost);
    azimuth(index, rot, lost);
  }
  void rotation(std::uint32_t rot, std::uint32_t from = 0, std::uint32_t to = kAz) {
    for (std::uint32_t i = from; i < to; ++i) azimuth(i, rot);
  }
};

std::uint8_t row_tag(const cfear::PolarScanView& v, std::uint32_t row) {
  return v.bins8[row * v.row_stride];
}
}  // namespace

TEST_CASE("a full rotation is finished on its last azimuth, in angle order") {
  Feeder f;
  f.rotation(0);
  REQUIRE(f.out.size() == 1);
  const auto& s = f.out[0];
  CHECK(s.fate == ScanFate::Ready);
  CHECK(s.view.azimuth_count == kAz);
  CHECK(s.view.bin_count == kBins);
  for (std::uint32_t r = 0; r < kAz; ++r) CHECK(row_tag(s.view, r) == r % 256);
  for (std::uint32_t r = 1; r < kAz; ++r) CHECK(s.view.azimuth_rad[r] > s.view.azimuth_rad[r - 1]);
  for (std::uint32_t r = 0; r < kAz; ++r) CHECK(s.encoder_ticks[r] == r * (kEnc / kAz));
  CHECK(s.view.range_resolution_m == 0.0438);
  CHECK_FALSE(s.reset);
}

TEST_CASE("a rotation without its last azimuth ends at the 0/360 wrap") {
  Feeder f;
  f.rotation(0, 0, kAz - 1);
  CHECK(f.out.empty());
  f.azimuth(0, 1);
  REQUIRE(f.out.size() == 1);
  CHECK(f.out[0].fate == ScanFate::Ready);
  CHECK(f.out[0].received == kAz - 1);
}

TEST_CASE("missing azimuths: within the share kept and compacted, beyond it dropped") {
  Feeder f;
  for (std::uint32_t i = 0; i < kAz; ++i)
    if (i != 10 && i != 20) f.azimuth(i);
  REQUIRE(f.out.size() == 1);
  const auto& s = f.out[0];
  CHECK(s.fate == ScanFate::Ready);
  REQUIRE(s.view.azimuth_count == kAz - 2);
  CHECK(row_tag(s.view, 9) == 9);
  CHECK(row_tag(s.view, 10) == 11);  // row 10 was missing: rows moved down
  CHECK(row_tag(s.view, 19) == 21);
  CHECK(s.encoder_ticks[10] == 11 * (kEnc / kAz));  // ticks move with their rows
  for (std::uint32_t i = 0; i < kAz; ++i)
    if (i % 10 != 0) f.azimuth(i, 1);  // 10 % missing > 5 %
  REQUIRE(f.out.size() == 2);
  CHECK(f.out[1].fate == ScanFate::Incomplete);
  CHECK(f.out[1].received == kAz - kAz / 10);
}

TEST_CASE("duplicates are discarded and counted") {
  Feeder f;
  for (std::uint32_t i = 0; i < kAz; ++i) {
    f.azimuth(i);
    if (i == 5) {
      f.sweep--;  // the same packet again
      f.azimuth(i);
    }
    if (i == 7) f.azimuth(6);  // index 6 again with a new sweep counter
  }
  REQUIRE(f.out.size() == 1);
  CHECK(f.out[0].fate == ScanFate::Ready);
  CHECK(f.out[0].view.azimuth_count == kAz);
  CHECK(f.assembler.stats().duplicates == 2);
}

TEST_CASE("out-of-order azimuths land at their angle") {
  Feeder f;
  for (std::uint32_t i = 0; i < kAz; i += 2) {  // pairs swapped in transit
    f.sweep = static_cast<std::uint16_t>(1000 + i + 1);
    f.azimuth(i + 1);
    f.sweep = static_cast<std::uint16_t>(1000 + i);
    f.azimuth(i);
  }
  // The last index came before its neighbour: the scan ends on 399 with 398 still missing,
  // which then arrives late.
  REQUIRE(f.out.size() == 1);
  CHECK(f.out[0].fate == ScanFate::Ready);
  CHECK(f.out[0].received == kAz - 1);
  CHECK(f.assembler.stats().out_of_order > 100);
  CHECK(f.assembler.stats().late == 1);
  for (std::uint32_t r = 1; r < f.out[0].view.azimuth_count; ++r)
    CHECK(f.out[0].view.azimuth_rad[r] > f.out[0].view.azimuth_rad[r - 1]);
}

TEST_CASE("a packet of a finished rotation arriving late is discarded") {
  Feeder f;
  f.rotation(0);
  const std::uint16_t next = f.sweep;
  f.sweep = static_cast<std::uint16_t>(next - 3);  // an older packet (sent before the last one)
  f.azimuth(kAz - 3, 0);  // late, after the rotation ended
  f.sweep = next;
  f.rotation(1);
  REQUIRE(f.out.size() == 2);
  CHECK(f.assembler.stats().late == 1);
  CHECK(f.out[1].view.azimuth_count == kAz);
  CHECK(row_tag(f.out[1].view, 0) == 0);
}

TEST_CASE("a sweep-counter reset drops the partial scan and flags the next one") {
  Feeder f;
  f.rotation(0, 0, 200);
  f.sweep = 0;  // radar restarted
  f.rotation(1, 200);
  f.rotation(2);
  REQUIRE(f.out.size() == 3);
  CHECK(f.out[0].fate == ScanFate::Incomplete);  // the partial one before the restart
  CHECK(f.out[1].fate == ScanFate::Incomplete);  // 200..399 only
  CHECK(f.out[2].fate == ScanFate::Ready);
  CHECK(f.out[2].reset);  // the first complete scan after the restart resets the estimator
  CHECK(f.assembler.stats().sweep_resets == 1);
}

TEST_CASE("a sweep counter wrapping at 65536 is not a reset") {
  Feeder f;
  f.sweep = 65500;
  f.rotation(0);
  f.rotation(1);
  CHECK(f.assembler.stats().sweep_resets == 0);
  REQUIRE(f.out.size() == 2);
  CHECK(f.out[1].fate == ScanFate::Ready);
  CHECK_FALSE(f.out[1].reset);
}

TEST_CASE("azimuths the rx thread lost to a full ring make the scan an overflow drop") {
  Feeder f;
  f.rotation(0, 0, 100);
  f.azimuth(300, 0, 200);  // 200 azimuths were dropped before this one
  f.rotation(0, 301);
  REQUIRE(f.out.size() == 1);
  CHECK(f.out[0].fate == ScanFate::Overflow);
}

TEST_CASE("disconnect and new geometry end the partial scan; data before geometry is discarded") {
  ScanAssembler a(kAz, kBins, 0.05);
  std::vector<std::uint8_t> bins(kBins, 1);
  AzimuthPacket s;
  s.bins = bins.data();
  s.bin_count = kBins;
  CHECK(a.add(s) == 0);
  CHECK(a.stats().before_geometry == 1);
  Geometry g{kAz, kBins, kEnc, 0.05, 0.0, 4.0};
  a.set_geometry(g);
  for (std::uint16_t i = 0; i < 50; ++i) {
    s.sweep_counter = i;
    s.encoder_ticks = static_cast<std::uint16_t>(i * 14);
    a.add(s);
  }
  REQUIRE(a.disconnect() == 1);
  CHECK(a.finished(0).fate == ScanFate::Incomplete);
  CHECK(a.finished(0).received == 50);
  // A geometry beyond capacity is refused: azimuths are then discarded.
  g.bins = kBins + 1;
  a.set_geometry(g);
  s.sweep_counter = 51;
  a.add(s);
  CHECK(a.stats().before_geometry == 2);
}

TEST_CASE("double buffer: a finished scan stays intact while the next rotation fills") {
  Feeder f;
  f.rotation(0);
  REQUIRE(f.out.size() == 1);
  const cfear::PolarScanView first = f.out[0].view;
  f.rotation(1, 0, 300);
  CHECK(row_tag(first, 0) == 0);
  CHECK(first.bins8[1] == 0);  // rotation tag of scan 0, untouched by rotation 1
  CHECK(first.bins8[first.row_stride * 299 + 1] == 0);
}

TEST_CASE("reset rule: a restart, or a gap over reset_gap between processed scans") {
  ResetRule rule(1'500'000'000);
  CHECK(rule.before(1'000'000'000, false) == ResetRule::Reason::None);  // nothing processed yet
  CHECK(rule.before(1'000'000'000, true) == ResetRule::Reason::Restart);
  rule.processed(1'000'000'000);
  CHECK(rule.before(2'500'000'000, false) == ResetRule::Reason::None);  // exactly the gap: kept
  CHECK(rule.before(2'500'000'001, false) == ResetRule::Reason::Gap);
  CHECK(rule.before(-600'000'000, false) == ResetRule::Reason::Gap);    // time went back
  CHECK(rule.before(2'600'000'000, true) == ResetRule::Reason::Restart);
}

TEST_CASE("a rotation boundary lost to a full ring is found by the sweep counter, not merged") {
  // Found by scripts/soak under overload: the end of rotation 0 and the start of rotation 1
  // were dropped in rx, and rotation 1's surviving azimuths (350..399) lie above rotation 0's
  // last one (300): by angle alone they were placed into rotation 0's scan.
  Feeder f;
  f.rotation(0, 0, 301);
  f.after_loss((kAz - 301) + 350, 350, 1);  // 449 packets lost
  REQUIRE(f.out.size() == 1);  // rotation 0 ended when rotation 1's first azimuth arrived
  CHECK(f.out[0].received == 301);
  f.rotation(1, 351, kAz);
  REQUIRE(f.out.size() == 2);
  CHECK(f.out[1].received == kAz - 350);
  CHECK(f.out[1].fate == ScanFate::Overflow);  // the ring's losses are its reason
  // A short gap inside a rotation (a few lost packets) does not split it.
  Feeder g;
  g.rotation(0, 0, 200);
  g.sweep = static_cast<std::uint16_t>(g.sweep + 5);
  g.rotation(0, 205, kAz);
  REQUIRE(g.out.size() == 1);
  CHECK(g.out[0].received == kAz - 5);
}

TEST_CASE("more than a rotation lost to a full ring ends the rotation, whatever the 16-bit counter says") {
  // Found by scripts/soak under overload: 40000 azimuths (100 rotations) dropped in rx put the
  // counter 40001 on, which the 16-bit comparison reads as a step back: the next rotation's
  // azimuths were taken for late packets of rotation 0 and merged into its scan.
  Feeder f;
  f.rotation(0, 0, 300);
  constexpr std::uint32_t kLost = 40000;
  f.after_loss(kLost, 350, 100);
  REQUIRE(f.out.size() == 1);  // rotation 0 ended at the first azimuth after the loss
  CHECK(f.out[0].received == 300);
  f.rotation(100, 351, kAz);
  REQUIRE(f.out.size() == 2);
  CHECK(f.out[1].received == kAz - 350);
  CHECK(f.out[1].fate == ScanFate::Overflow);
  CHECK(f.assembler.stats().sweep_resets == 0);
  CHECK(f.assembler.stats().late == 0);
  // The packet after the loss is the counter's new reference: the next rotation is normal.
  f.rotation(101);
  REQUIRE(f.out.size() == 3);
  CHECK(f.out[2].fate == ScanFate::Ready);
  CHECK_FALSE(f.out[2].reset);
}

TEST_CASE("a rotation that lost its end to a full ring is not merged with the next one's start") {
  // Found by scripts/soak (run 3) under overload: rotation 0 kept azimuths 0..150, the ring
  // dropped 151..399, and rotation 1 arrived whole from index 0. The angle went back by less
  // than half a turn and the sweep counter said exactly the rotation's remainder went by, so
  // rotation 1 was placed into rotation 0's scan (151 duplicates, one scan unaccounted).
  // Also the smallest such rotation: two azimuths kept, and the next rotation from index 0 (soak
  // run 4: the old "more packets than the rotation had left, two to spare" test missed it).
  for (const std::uint32_t kept : {151U, 2U}) {
    INFO("rotation 0 kept " << kept << " azimuths");
    Feeder f;
    f.rotation(0, 0, kept);
    f.after_loss(kAz - kept, 0, 1);
    REQUIRE(f.out.size() == 1);
    CHECK(f.out[0].received == kept);
    f.rotation(1, 1, kAz);
    REQUIRE(f.out.size() == 2);
    CHECK(f.out[1].received == kAz);
    CHECK(f.out[1].fate == ScanFate::Ready);
    CHECK(f.assembler.stats().duplicates == 0);
  }
  // Encoder rounding (in order, an index up to two back) does not split a rotation.
  Feeder g;
  g.rotation(0, 0, 200);
  g.azimuth(197, 0);
  g.rotation(0, 200, kAz);
  REQUIRE(g.out.size() == 1);
  CHECK(g.out[0].received == kAz);
  CHECK(g.assembler.stats().duplicates == 1);  // 197 again
}
