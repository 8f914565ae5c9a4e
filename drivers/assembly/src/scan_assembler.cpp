// Azimuth packets -> rotations (rules in scan_assembler.hpp).
#include "cfear/assembly/scan_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "cfear/assembly/sweep_counter.hpp"

namespace cfear::assembly {

ScanAssembler::ScanAssembler(std::uint32_t max_azimuths, std::uint32_t max_bins, double max_missing_share)
    : max_azimuths_(max_azimuths), max_bins_(max_bins), max_missing_share_(max_missing_share) {
  if (max_azimuths == 0 || max_bins == 0) throw std::invalid_argument("ScanAssembler: zero capacity");
  for (Buffer& b : buffers_) {
    b.bins.assign(static_cast<std::size_t>(max_azimuths) * max_bins, 0);
    b.angle.assign(max_azimuths, 0.0);
    b.stamp.assign(max_azimuths, 0);
    b.ticks.assign(max_azimuths, 0);
    b.present.assign(max_azimuths, 0);
  }
}

void ScanAssembler::start_scan(bool reset) {
  Buffer& b = buffers_[current_];
  std::fill(b.present.begin(), b.present.end(), std::uint8_t{0});
  b.received = 0;
  b.max_index = 0;
  b.overflow_losses = pending_overflow_;
  b.last_recv_ns = 0;
  b.reset = reset;
  pending_overflow_ = 0;
  open_ = true;
  expect_start_ = false;
}

// Received rows only, in index (angle) order. Rows only move down.
void ScanAssembler::compact(Buffer& b, AssembledScan& out) const {
  std::uint32_t rows = 0;
  for (std::uint32_t i = 0; i < geometry_.azimuths; ++i) {
    if (b.present[i] == 0) continue;
    if (rows != i) {
      std::memmove(&b.bins[static_cast<std::size_t>(rows) * max_bins_],
                   &b.bins[static_cast<std::size_t>(i) * max_bins_], geometry_.bins);
      b.angle[rows] = b.angle[i];
      b.stamp[rows] = b.stamp[i];
      b.ticks[rows] = b.ticks[i];
    }
    ++rows;
  }
  cfear::PolarScanView& v = out.view;
  v.azimuth_count = rows;
  v.bin_count = geometry_.bins;
  v.row_stride = max_bins_;
  v.depth = cfear::BinDepth::U8;
  v.bins8 = b.bins.data();
  v.azimuth_rad = b.angle.data();
  v.stamp_ns = b.stamp.data();
  v.range_resolution_m = geometry_.range_resolution_m;
  v.range_offset_m = geometry_.range_offset_m;
  out.encoder_ticks = b.ticks.data();
}

void ScanAssembler::finish_scan(std::size_t& emitted, bool force_drop) {
  Buffer& b = buffers_[current_];
  const std::uint32_t expected = geometry_.azimuths;
  const std::uint32_t missing = expected > b.received ? expected - b.received : 0;
  const bool too_few = static_cast<double>(missing) > max_missing_share_ * static_cast<double>(expected);
  AssembledScan& out = out_[emitted++];
  out = AssembledScan{};
  out.expected = expected;
  out.received = b.received;
  out.last_recv_ns = b.last_recv_ns;
  out.reset = b.reset;
  if (force_drop || too_few || b.received == 0) {
    out.fate = b.overflow_losses > 0 ? ScanFate::Overflow : ScanFate::Incomplete;
    // A reset that was flagged on a dropped scan still applies to the next one.
    pending_reset_ = pending_reset_ || b.reset;
  } else {
    compact(b, out);
    out.fate = ScanFate::Ready;
  }
  current_ ^= 1U;
  open_ = false;
}

void ScanAssembler::place(const AzimuthPacket& p, std::uint32_t index) {
  Buffer& b = buffers_[current_];
  if (b.present[index] != 0) {
    ++stats_.duplicates;
    return;
  }
  if (b.received > 0 && index < b.max_index) ++stats_.out_of_order;
  std::uint8_t* row = &b.bins[static_cast<std::size_t>(index) * max_bins_];
  const std::uint32_t n = std::min(p.bin_count, geometry_.bins);
  if (n > 0) std::memcpy(row, p.bins, n);
  if (n < geometry_.bins) std::memset(row + n, 0, geometry_.bins - n);  // short packet: no returns
  b.angle[index] = cfear::encoder_to_radians(p.encoder_ticks, geometry_.encoder_size);
  b.stamp[index] = p.stamp_ns;
  b.ticks[index] = p.encoder_ticks;
  b.present[index] = 1;
  b.max_index = b.received == 0 ? index : std::max(b.max_index, index);
  ++b.received;
  b.last_recv_ns = std::max(b.last_recv_ns, p.recv_ns);
}

std::size_t ScanAssembler::end_partial() {
  std::size_t emitted = 0;
  if (open_) finish_scan(emitted, false);
  expect_start_ = false;
  return emitted;
}

std::size_t ScanAssembler::set_geometry(const Geometry& g) {
  const std::size_t emitted = end_partial();
  // A new connection: sweep counters are compared within one connection only (across a
  // reconnect the radar kept counting; a long gap resets the estimator by time instead).
  have_sweep_ = false;
  geometry_ = (g.azimuths <= max_azimuths_ && g.bins <= max_bins_ && g.encoder_size > 0) ? g : Geometry{};
  return emitted;
}

std::size_t ScanAssembler::disconnect() { return end_partial(); }

std::size_t ScanAssembler::add(const AzimuthPacket& p) {
  std::size_t emitted = 0;
  ++stats_.azimuths;
  if (open_) buffers_[current_].overflow_losses += p.dropped_before;
  else pending_overflow_ += p.dropped_before;
  const std::uint32_t n = geometry_.azimuths;
  if (n == 0) {
    ++stats_.before_geometry;
    return emitted;
  }
  if (p.bin_count > max_bins_) {
    ++stats_.over_capacity;
    return emitted;
  }

  // Sweep counter: +1 per packet. A small step forward is normal (gaps are lost packets), a
  // small step back is a late packet; anything else is a radar restart.
  bool stepped_back = false;  // an older packet than the newest seen: may belong to a finished scan
  std::uint32_t advanced = 0;  // packets the radar sent since the last one we took (sweep counter)
  if (have_sweep_ && p.dropped_before > n) {
    // More than a rotation was lost to a full ring: the rotation in progress has ended, and
    // after 32768 or more the 16-bit counter cannot tell lost packets from late ones or a
    // restart. Take this packet as the new reference, as after a reconnect.
    last_sweep_ = p.sweep_counter;
    advanced = p.dropped_before + 1;
  } else if (have_sweep_) {
    // Azimuths the producer dropped (full ring) still advanced the radar's counter.
    const SweepStep step = sweep_step(last_sweep_, p.sweep_counter, 2 * n + p.dropped_before);
    switch (step.kind) {
      case SweepStep::Kind::Repeat: ++stats_.duplicates; return emitted;
      case SweepStep::Kind::Forward:
        last_sweep_ = p.sweep_counter;
        advanced = step.advanced;
        break;
      case SweepStep::Kind::Restart:
        ++stats_.sweep_resets;
        if (open_) finish_scan(emitted, true);
        pending_reset_ = true;
        expect_start_ = false;
        last_sweep_ = p.sweep_counter;
        break;
      case SweepStep::Kind::Back: stepped_back = true; break;
    }
  } else {
    have_sweep_ = true;
    last_sweep_ = p.sweep_counter;
  }

  const std::uint64_t ticks = p.encoder_ticks % geometry_.encoder_size;
  const auto index = static_cast<std::uint32_t>(
      ((ticks * n + geometry_.encoder_size / 2) / geometry_.encoder_size) % n);
  const std::uint32_t half = n / 2;

  if (open_) {
    const Buffer& b = buffers_[current_];
    // Wrapped through 0/360 deg: the next rotation started. Seen by the angle going back by
    // more than half a turn; or, when the rest of this rotation and the start of the next were
    // lost (a full receive ring), by the sweep counter, one packet per azimuth as Navtech radars
    // send: in this rotation the packet would sit `advanced` indices after the newest one, in
    // the next one a whole rotation earlier; whichever its index is nearer says which (encoder
    // rounding moves it by an index or two, not by half a rotation).
    const bool wrapped = index + half < b.max_index;
    const bool next_by_counter =
        advanced > 0 && static_cast<std::int64_t>(b.max_index) + advanced - static_cast<std::int64_t>(index) > half;
    if (b.received > 0 && (wrapped || next_by_counter)) {
      // The losses before this packet straddle the boundary: the new rotation lost some too.
      if (!wrapped) pending_overflow_ += p.dropped_before;
      finish_scan(emitted, false);
    } else if (stepped_back && b.received > 0 && index > b.max_index + half) {
      ++stats_.late;  // belongs to the previous rotation
      return emitted;
    }
  }
  if (!open_) {
    if (stepped_back && expect_start_ && index >= half) {
      ++stats_.late;
      return emitted;
    }
    start_scan(pending_reset_);
    pending_reset_ = false;
  }
  place(p, index);
  if (index == n - 1) {
    finish_scan(emitted, false);
    expect_start_ = true;
  }
  return emitted;
}

}  // namespace cfear::assembly
