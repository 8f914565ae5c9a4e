#include "cfear/filter.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <cmath>
#include <functional>
#include <limits>

namespace cfear {
namespace {

// 16-byte vectors of bins (GCC/Clang vector extensions).
template <typename Bin>
struct Vec16;
template <>
struct Vec16<std::uint8_t> {
  typedef std::uint8_t type __attribute__((vector_size(16)));
};
template <>
struct Vec16<std::uint16_t> {
  typedef std::uint16_t type __attribute__((vector_size(16)));
};

// Bins at or above `threshold` in row[first, last), appended to `out` in ascending order.
// 16 bytes are compared at once (GCC/Clang vector extensions: SSE2 on x86-64, NEON on
// aarch64); a lane that passes sets the top bit of its lane in the mask words, which are
// walked with count-trailing-zeros. Real scans have ~60 such bins in ~3700, so most 64-byte
// blocks hold none: four vectors are compared and tested together, and only a block with a
// passing lane is walked vector by vector.
template <typename Bin>
std::uint32_t collect(const Bin* row, std::uint32_t first, std::uint32_t last, Bin threshold,
                      std::uint32_t* out) noexcept {
  using Vec = typename Vec16<Bin>::type;
  using Mask = decltype(Vec{} >= Vec{});
  constexpr std::uint32_t kLanes = 16 / sizeof(Bin);
  constexpr std::uint32_t kLaneBits = 8 * sizeof(Bin);
  constexpr std::uint32_t kBlock = 4;  // vectors per block
  constexpr std::uint64_t kTopBits = sizeof(Bin) == 1 ? 0x8080808080808080ULL : 0x8000800080008000ULL;
  Vec t{};
  for (std::uint32_t i = 0; i < kLanes; ++i) t[i] = threshold;
  std::uint32_t n = 0;
  const auto words_of = [](const Mask& mask) {
    std::array<std::uint64_t, 2> words;
    std::memcpy(words.data(), &mask, sizeof words);
    return words;
  };
  const auto walk = [&](const Mask& pass, std::uint32_t at) {
    const auto words = words_of(pass);
    for (std::uint32_t w = 0; w < 2; ++w) {
      for (std::uint64_t m = words[w] & kTopBits; m != 0; m &= m - 1) {
        out[n++] = at + w * (kLanes / 2) + static_cast<std::uint32_t>(std::countr_zero(m)) / kLaneBits;
      }
    }
  };
  const auto compare = [&](std::uint32_t at) {
    Vec v;
    std::memcpy(&v, row + at, sizeof v);
    return v >= t;  // all ones in a passing lane
  };
  std::uint32_t j = first;
  for (; j + kBlock * kLanes <= last; j += kBlock * kLanes) {
    const Mask p0 = compare(j);
    const Mask p1 = compare(j + kLanes);
    const Mask p2 = compare(j + 2 * kLanes);
    const Mask p3 = compare(j + 3 * kLanes);
    const auto any = words_of((p0 | p1) | (p2 | p3));
    if ((any[0] | any[1]) == 0) continue;
    walk(p0, j);
    walk(p1, j + kLanes);
    walk(p2, j + 2 * kLanes);
    walk(p3, j + 3 * kLanes);
  }
  for (; j + kLanes <= last; j += kLanes) walk(compare(j), j);
  for (; j < last; ++j) {
    if (row[j] >= threshold) out[n++] = j;
  }
  return n;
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

KStrongestFilter::KStrongestFilter(std::uint32_t max_bins)
    : candidates_(max_bins), values_(max_bins), histogram_(256, 0) {}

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
  std::uint32_t* const cand = candidates_.data();

  for (std::uint32_t a = 0; a < scan.azimuth_count; ++a) {
    const Bin* row = bins + static_cast<std::size_t>(a) * scan.row_stride;
    // Pass 1: the (few) bins >= z_min, in bin order.
    const std::uint32_t n = collect(row, gate.first, gate.last, threshold, cand);
    // Pass 2: the k strongest of them, ties going to the nearer bin: every bin stronger than
    // the k-th strongest intensity, and the nearest of those equal to it.
    Bin cut = threshold;
    std::uint32_t at_cut = n;  // how many bins of intensity `cut` are kept
    if (n > k) select_cut(row, cand, n, k, cut, at_cut);
    for (std::uint32_t c = 0; c < n; ++c) {
      const std::uint32_t bin = cand[c];
      const Bin value = row[bin];
      if (value < cut || (value == cut && at_cut == 0)) continue;
      if (value == cut) --at_cut;
      if (count == out.size()) {
        truncated_ = true;
        return count;
      }
      PolarPoint& p = out[count++];
      p.range_m = scan.range_offset_m + scan.range_resolution_m * (static_cast<double>(bin) + 0.5);
      p.angle_rad = scan.azimuth_rad[a];
      p.stamp_ns = scan.stamp_ns[a];
      p.intensity = static_cast<float>(value);
      p.azimuth = a;
    }
  }
  return count;
}

template <typename Bin>
void KStrongestFilter::select_cut(const Bin* row, const std::uint32_t* cand, std::uint32_t n, std::uint32_t k,
                                  Bin& cut, std::uint32_t& at_cut) noexcept {
  if constexpr (sizeof(Bin) == 1) {
    // 8-bit: a histogram of the candidates' intensities, walked down from the strongest.
    std::uint32_t v = 0;
    for (std::uint32_t c = 0; c < n; ++c) {
      const Bin value = row[cand[c]];
      ++histogram_[value];
      v = std::max<std::uint32_t>(v, value);
    }
    std::uint32_t above = 0;
    while (above + histogram_[v] < k) above += histogram_[v--];
    cut = static_cast<Bin>(v);
    at_cut = k - above;
    for (std::uint32_t c = 0; c < n; ++c) histogram_[row[cand[c]]] = 0;
  } else {
    // 16-bit: the k-th largest intensity by partial selection.
    for (std::uint32_t c = 0; c < n; ++c) values_[c] = row[cand[c]];
    std::nth_element(values_.begin(), values_.begin() + (k - 1), values_.begin() + n, std::greater<>());
    cut = values_[k - 1];
    at_cut = static_cast<std::uint32_t>(std::count(values_.begin(), values_.begin() + k, cut));
  }
}

template std::uint32_t KStrongestFilter::run_typed<std::uint8_t>(const PolarScanView&, const std::uint8_t*,
                                                                 const FilterParams&, std::span<PolarPoint>) noexcept;
template std::uint32_t KStrongestFilter::run_typed<std::uint16_t>(const PolarScanView&, const std::uint16_t*,
                                                                  const FilterParams&, std::span<PolarPoint>) noexcept;

}  // namespace cfear
