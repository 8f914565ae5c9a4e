#include "cfear/spatial_grid.hpp"

#include <bit>

namespace cfear {

SpatialGrid::SpatialGrid(std::uint32_t max_index, std::uint32_t max_cells)
    : max_cells_(std::max<std::uint32_t>(max_cells, 1)) {
  // Load factor <= 0.5 keeps linear probing short.
  const std::uint32_t slots = std::bit_ceil(2U * max_cells_);
  shift_ = 64U - static_cast<std::uint32_t>(std::countr_zero(slots));
  mask_ = slots - 1U;
  keys_.assign(slots, 0);
  slot_generation_.assign(slots, 0);
  ordinal_.assign(slots, 0);
  const std::uint32_t points = std::max<std::uint32_t>(max_index, 1);
  inserted_.assign(points, 0);
  cell_of_.assign(points, 0);
  order_.assign(points, 0);
  start_.assign(max_cells_ + 1, 0);
}

void SpatialGrid::clear(double cell_size) noexcept {
  cell_ = cell_size > 0.0 ? cell_size : 1.0;
  inv_cell_ = 1.0 / cell_;
  occupied_count_ = 0;
  inserted_count_ = 0;
  built_ = false;
  if (++generation_ == 0) {  // wrapped: invalidate explicitly, once every 2^32 builds
    std::fill(slot_generation_.begin(), slot_generation_.end(), 0U);
    generation_ = 1;
  }
}

std::uint32_t SpatialGrid::find(std::uint64_t k) const noexcept {
  for (std::uint32_t s = hash(k);; s = (s + 1U) & mask_) {
    if (slot_generation_[s] != generation_) return kNone;
    if (keys_[s] == k) return s;
  }
}

bool SpatialGrid::insert(std::uint32_t index, const Eigen::Vector2d& p) noexcept {
  if (index >= order_.size() || inserted_count_ == inserted_.size()) return false;
  built_ = false;
  const std::uint64_t k = key(coord(p.x()), coord(p.y()));
  // Points arrive in runs (the bins of one azimuth) that mostly share a cell.
  if (inserted_count_ > 0 && k == last_key_) {
    inserted_[inserted_count_] = index;
    cell_of_[inserted_count_] = last_cell_;
    ++inserted_count_;
    return true;
  }
  std::uint32_t s = hash(k);
  for (;; s = (s + 1U) & mask_) {
    if (slot_generation_[s] != generation_) {
      if (occupied_count_ == max_cells_) return false;
      slot_generation_[s] = generation_;
      keys_[s] = k;
      ordinal_[s] = occupied_count_++;
      break;
    }
    if (keys_[s] == k) break;
  }
  last_key_ = k;
  last_cell_ = ordinal_[s];
  inserted_[inserted_count_] = index;
  cell_of_[inserted_count_] = last_cell_;
  ++inserted_count_;
  return true;
}

void SpatialGrid::build() noexcept {
  // Counting sort of the insertions by cell, stable, so each cell keeps insertion order.
  std::fill_n(start_.begin(), occupied_count_ + 1, 0U);
  for (std::uint32_t i = 0; i < inserted_count_; ++i) ++start_[cell_of_[i] + 1];
  for (std::uint32_t c = 0; c < occupied_count_; ++c) start_[c + 1] += start_[c];
  // start_[c] is now the first position of cell c; advance a cursor per cell, then undo.
  for (std::uint32_t i = 0; i < inserted_count_; ++i) order_[start_[cell_of_[i]]++] = inserted_[i];
  for (std::uint32_t c = occupied_count_; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  built_ = true;
}

}  // namespace cfear
