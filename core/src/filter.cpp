#include "cfear/filter.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace cfear {
namespace {

constexpr std::uint32_t kBlock = 32;  // bins tested at once for "anything >= z_min here?"

// Block maximum; written as a plain loop so the compiler vectorises it.
template <typename Bin>
inline Bin block_max(const Bin* p) noexcept {
  Bin m = 0;
  for (std::uint32_t i = 0; i < kBlock; ++i) m = p[i] > m ? p[i] : m;
  return m;
}

}  // namespace

BinRange gated_bins(const PolarScanView& scan, double min_range_m, double max_range_m) noexcept {
  const double res = scan.range_resolution_m;
  const double off = scan.range_offset_m;
  const auto range_of = [&](double j) { return off + res * (j + 0.5); };
  const double n = static_cast<double>(scan.bin_count);
  // First index with centre >= min_range, last index with centre <= max_range; the floating
  // estimate is corrected by one step either way so the gate is exact at the boundary.
  double first = std::clamp(std::ceil((min_range_m - off) / res - 0.5), 0.0, n);
  if (first > 0.0 && range_of(first - 1.0) >= min_range_m) first -= 1.0;
  if (first < n && range_of(first) < min_range_m) first += 1.0;
  double last = std::clamp(std::floor((max_range_m - off) / res - 0.5) + 1.0, 0.0, n);
  if (last < n && range_of(last) <= max_range_m) last += 1.0;
  if (last > 0.0 && range_of(last - 1.0) > max_range_m) last -= 1.0;
  if (last < first) last = first;
  return {static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last)};
}

KStrongestFilter::KStrongestFilter(std::uint32_t max_bins) : candidates_(max_bins) {}

std::uint32_t KStrongestFilter::run(const PolarScanView& scan, const FilterParams& params,
                                    std::span<PolarPoint> out) noexcept {
  truncated_ = false;
  if (scan.depth == BinDepth::U8) return run_typed(scan, scan.bins8, params, out);
  return run_typed(scan, scan.bins16, params, out);
}

template <typename Bin>
std::uint32_t KStrongestFilter::run_typed(const PolarScanView& scan, const Bin* bins,
                                          const FilterParams& params,
                                          std::span<PolarPoint> out) noexcept {
  constexpr double kMaxBin = static_cast<double>(std::numeric_limits<Bin>::max());
  const double z = std::ceil(params.z_min);
  if (!(z <= kMaxBin) || params.k == 0) return 0;  // nothing can pass
  const Bin threshold = static_cast<Bin>(std::max(z, 0.0));
  const BinRange gate = gated_bins(scan, params.min_range_m, params.max_range_m);
  const std::uint32_t k = params.k;
  std::uint32_t count = 0;

  for (std::uint32_t a = 0; a < scan.azimuth_count; ++a) {
    const Bin* row = bins + static_cast<std::size_t>(a) * scan.row_stride;
    // Pass 1: collect the (few) bins >= z_min, skipping whole blocks below it.
    std::uint32_t n = 0;
    std::uint32_t j = gate.first;
    for (; j + kBlock <= gate.last; j += kBlock) {
      if (block_max(row + j) < threshold) continue;
      for (std::uint32_t i = j; i < j + kBlock; ++i) {
        if (row[i] >= threshold) {
          candidates_[n++] = (static_cast<std::uint64_t>(row[i]) << 32) | (0xFFFFFFFFU - i);
        }
      }
    }
    for (; j < gate.last; ++j) {
      if (row[j] >= threshold) {
        candidates_[n++] = (static_cast<std::uint64_t>(row[j]) << 32) | (0xFFFFFFFFU - j);
      }
    }
    // Pass 2: partial selection of the k strongest (ties: the nearer bin wins).
    auto* begin = candidates_.data();
    if (n > k) {
      std::nth_element(begin, begin + (k - 1), begin + n, std::greater<>());
      n = k;
    }
    std::sort(begin, begin + n, [](std::uint64_t l, std::uint64_t r) {
      return (l & 0xFFFFFFFFU) > (r & 0xFFFFFFFFU);  // ascending bin index
    });
    for (std::uint32_t c = 0; c < n; ++c) {
      if (count == out.size()) {
        truncated_ = true;
        return count;
      }
      const std::uint32_t bin = 0xFFFFFFFFU - static_cast<std::uint32_t>(candidates_[c] & 0xFFFFFFFFU);
      PolarPoint& p = out[count++];
      p.range_m = scan.range_offset_m + scan.range_resolution_m * (static_cast<double>(bin) + 0.5);
      p.angle_rad = scan.azimuth_rad[a];
      p.stamp_ns = scan.stamp_ns[a];
      p.intensity = static_cast<float>(candidates_[c] >> 32);
      p.azimuth = a;
    }
  }
  return count;
}

}  // namespace cfear
