#pragma once
// Fixed-capacity spatial hash grid for 2-D neighbour queries. Capacity (number of point
// indices and hash slots) is fixed at construction; clear() is O(1) (a generation counter
// invalidates all slots), so rebuilding per scan never allocates or sweeps memory.
//
// Usage: clear(cell_size); insert(index, position) for every point; then visit the points
// of the cells overlapping a query disc with for_each_near(). Callers test the exact distance.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace cfear {

class SpatialGrid {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  // `max_index`: indices passed to insert() are < max_index; `max_cells`: distinct cells.
  SpatialGrid(std::uint32_t max_index, std::uint32_t max_cells);

  void clear(double cell_size) noexcept;
  // False (point ignored) when the index is out of range or the table is full.
  bool insert(std::uint32_t index, const Eigen::Vector2d& p) noexcept;

  double cell_size() const noexcept { return cell_; }
  std::uint32_t occupied_cells() const noexcept { return occupied_count_; }
  // Head of the index list of the i-th occupied cell (insertion order of cells).
  std::uint32_t occupied_head(std::uint32_t i) const noexcept { return head_[occupied_[i]]; }
  std::uint32_t next(std::uint32_t index) const noexcept { return next_[index]; }

  template <typename Visit>  // Visit: void(std::uint32_t index)
  void for_each_near(const Eigen::Vector2d& p, double radius, Visit&& visit) const noexcept {
    const std::int64_t x0 = coord(p.x() - radius);
    const std::int64_t x1 = coord(p.x() + radius);
    const std::int64_t y0 = coord(p.y() - radius);
    const std::int64_t y1 = coord(p.y() + radius);
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      for (std::int64_t cy = y0; cy <= y1; ++cy) {
        const std::uint32_t slot = find(key(cx, cy));
        if (slot == kNone) continue;
        for (std::uint32_t i = head_[slot]; i != kNone; i = next_[i]) visit(i);
      }
    }
  }

 private:
  std::int64_t coord(double v) const noexcept {
    // Clamped (NaN included) so that a wild coordinate never overflows the conversion.
    const double s = v * inv_cell_;
    return static_cast<std::int64_t>(s >= -1.0e9 ? (s <= 1.0e9 ? std::floor(s) : 1.0e9) : -1.0e9);
  }
  static std::uint64_t key(std::int64_t cx, std::int64_t cy) noexcept {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
           static_cast<std::uint32_t>(cy);
  }
  std::uint32_t hash(std::uint64_t k) const noexcept {
    return static_cast<std::uint32_t>((k * 0x9E3779B97F4A7C15ULL) >> shift_);
  }
  std::uint32_t find(std::uint64_t k) const noexcept;

  double cell_ = 1.0;
  double inv_cell_ = 1.0;
  std::uint32_t generation_ = 1;
  std::uint32_t shift_ = 63;
  std::uint32_t mask_ = 0;
  std::uint32_t max_cells_ = 0;
  std::uint32_t occupied_count_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> slot_generation_;
  std::vector<std::uint32_t> head_;
  std::vector<std::uint32_t> occupied_;  // slots in use, in insertion order
  std::vector<std::uint32_t> next_;      // per point index: next index in the same cell
};

}  // namespace cfear
