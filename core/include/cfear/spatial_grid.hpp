#pragma once
// Fixed-capacity spatial hash grid for 2-D neighbour queries. Capacity (number of point
// indices and hash slots) is fixed at construction; clear() is O(1) (a generation counter
// invalidates all slots), so rebuilding per scan never allocates or sweeps memory.
//
// Usage: clear(cell_size); insert(index, position) for every point; build(); then visit the
// points of the cells overlapping a query disc with for_each_near(), or the points of one
// occupied cell with cell_points(). Callers test the exact distance. build() lays every
// cell's indices out contiguously (in insertion order), so queries read memory in order.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace cfear {

class SpatialGrid {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  // `max_index`: indices passed to insert() are < max_index, each inserted at most once per
  // build; `max_cells`: distinct cells.
  SpatialGrid(std::uint32_t max_index, std::uint32_t max_cells);

  void clear(double cell_size) noexcept;
  // False (point ignored) when the index is out of range or the table is full.
  bool insert(std::uint32_t index, const Eigen::Vector2d& p) noexcept;
  // Groups the inserted indices by cell; call after the last insert(). Until then queries
  // find nothing.
  void build() noexcept;

  double cell_size() const noexcept { return cell_; }
  std::uint32_t occupied_cells() const noexcept { return occupied_count_; }
  // Indices of the i-th occupied cell (cells in insertion order).
  std::span<const std::uint32_t> cell_points(std::uint32_t i) const noexcept {
    if (!built_ || i >= occupied_count_) return {};
    return {order_.data() + start_[i], start_[i + 1] - start_[i]};
  }

  template <typename Visit>  // Visit: void(std::uint32_t index)
  void for_each_near(const Eigen::Vector2d& p, double radius, Visit&& visit) const noexcept {
    for_each_near_run(p, radius, [&](std::uint32_t first, std::uint32_t last) {
      for (std::uint32_t k = first; k < last; ++k) visit(order_[k]);
    });
  }
  // The same cells as runs of positions in the grouped order, visit(first, last) per cell:
  // position k holds index grouped()[k]. A caller that keeps its own data in that order
  // reads it contiguously.
  template <typename Visit>  // Visit: void(std::uint32_t first, std::uint32_t last)
  void for_each_near_run(const Eigen::Vector2d& p, double radius, Visit&& visit) const noexcept {
    if (!built_) return;
    const std::int64_t x0 = coord(p.x() - radius);
    const std::int64_t x1 = coord(p.x() + radius);
    const std::int64_t y0 = coord(p.y() - radius);
    const std::int64_t y1 = coord(p.y() + radius);
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      for (std::int64_t cy = y0; cy <= y1; ++cy) {
        const std::uint32_t slot = find(key(cx, cy));
        if (slot == kNone) continue;
        const std::uint32_t c = ordinal_[slot];
        visit(start_[c], start_[c + 1]);
      }
    }
  }
  // Every inserted index, grouped by cell (empty until build()).
  std::span<const std::uint32_t> grouped() const noexcept {
    return built_ ? std::span<const std::uint32_t>(order_.data(), inserted_count_) : std::span<const std::uint32_t>{};
  }

 private:
  std::int64_t coord(double v) const noexcept {
    // Clamped (NaN included) so that a wild coordinate never overflows the conversion;
    // floor() by truncation and a correction (no libm call on baseline x86-64).
    const double s = v * inv_cell_;
    if (!(s >= -1.0e9)) return -1'000'000'000;
    if (s > 1.0e9) return 1'000'000'000;
    const auto i = static_cast<std::int64_t>(s);
    return i - static_cast<std::int64_t>(s < static_cast<double>(i));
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
  std::uint32_t inserted_count_ = 0;
  bool built_ = false;  // queries see nothing between clear()/insert() and build()
  std::uint64_t last_key_ = 0;   // cell of the previous insert() (valid while inserted_count_ > 0)
  std::uint32_t last_cell_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> slot_generation_;
  std::vector<std::uint32_t> ordinal_;   // per slot: its cell's number in insertion order
  std::vector<std::uint32_t> inserted_;  // indices in insertion order
  std::vector<std::uint32_t> cell_of_;   // per insertion: the cell's number
  std::vector<std::uint32_t> start_;     // per cell (+1): first position in order_
  std::vector<std::uint32_t> order_;     // indices grouped by cell
};

}  // namespace cfear
