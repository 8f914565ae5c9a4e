#pragma once
// k-strongest filter: per azimuth, keep up to k bins with intensity >= z_min whose bin
// centre lies inside [min_range, max_range]. The range gate is applied before choosing,
// so near-range leakage never takes a slot from a real return.
#include <cstdint>
#include <span>
#include <vector>

#include "cfear/config.hpp"
#include "cfear/scan.hpp"

namespace cfear {

struct PolarPoint {
  double range_m = 0.0;
  double angle_rad = 0.0;    // as given by the scan (sensor convention, before `clockwise`)
  std::int64_t stamp_ns = 0; // timestamp of the azimuth the point came from
  float intensity = 0.0F;
  std::uint32_t azimuth = 0; // row index in the scan
};

// Bin index range [first, last) whose centres r = offset + res * (j + 0.5) are inside
// [min_range, max_range], clamped to [0, bin_count).
struct BinRange {
  std::uint32_t first = 0;
  std::uint32_t last = 0;
};
BinRange gated_bins(const PolarScanView& scan, double min_range_m, double max_range_m) noexcept;

class KStrongestFilter {
 public:
  explicit KStrongestFilter(std::uint32_t max_bins);

  // Writes the filtered points, grouped by azimuth in row order and by bin within a row,
  // into `out`; returns how many. Stops (and sets truncated()) when `out` is full.
  // The view must have passed the input checks (non-null data, finite resolution).
  std::uint32_t run(const PolarScanView& scan, const FilterParams& params,
                    std::span<PolarPoint> out) noexcept;

  bool truncated() const noexcept { return truncated_; }

 private:
  template <typename Bin>
  std::uint32_t run_typed(const PolarScanView& scan, const Bin* bins, const FilterParams& params,
                          std::span<PolarPoint> out) noexcept;

  // The intensity `cut` of the k-th strongest of the n candidates, and how many bins of that
  // intensity the k strongest hold.
  template <typename Bin>
  void select_cut(const Bin* row, const std::uint32_t* cand, std::uint32_t n, std::uint32_t k, Bin& cut,
                  std::uint32_t& at_cut) noexcept;

  std::vector<std::uint32_t> candidates_;  // bins >= z_min of one azimuth, ascending
  std::vector<std::uint16_t> values_;      // their intensities (16-bit selection)
  std::vector<std::uint32_t> histogram_;   // per 8-bit intensity (8-bit selection), kept zero
  bool truncated_ = false;
};

}  // namespace cfear
