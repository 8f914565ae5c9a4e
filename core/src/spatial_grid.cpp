#include "cfear/spatial_grid.hpp"

#include <bit>

namespace cfear {

SpatialGrid::SpatialGrid(std::uint32_t max_index, std::uint32_t max_cells)
    : max_cells_(std::max<std::uint32_t>(max_cells, 1)), next_(std::max<std::uint32_t>(max_index, 1)) {
  // Load factor <= 0.5 keeps linear probing short.
  const std::uint32_t slots = std::bit_ceil(2U * max_cells_);
  shift_ = 64U - static_cast<std::uint32_t>(std::countr_zero(slots));
  mask_ = slots - 1U;
  keys_.assign(slots, 0);
  slot_generation_.assign(slots, 0);
  head_.assign(slots, kNone);
  occupied_.assign(max_cells_, 0);
}

void SpatialGrid::clear(double cell_size) noexcept {
  cell_ = cell_size > 0.0 ? cell_size : 1.0;
  inv_cell_ = 1.0 / cell_;
  occupied_count_ = 0;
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
  if (index >= next_.size()) return false;
  const std::uint64_t k = key(coord(p.x()), coord(p.y()));
  std::uint32_t s = hash(k);
  for (;; s = (s + 1U) & mask_) {
    if (slot_generation_[s] != generation_) {
      if (occupied_count_ == max_cells_) return false;
      slot_generation_[s] = generation_;
      keys_[s] = k;
      head_[s] = kNone;
      occupied_[occupied_count_++] = s;
      break;
    }
    if (keys_[s] == k) break;
  }
  next_[index] = head_[s];
  head_[s] = index;
  return true;
}

}  // namespace cfear
