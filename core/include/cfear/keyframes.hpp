#pragma once
// Ring of the s most recent keyframes. Each keyframe keeps its pose and its surface points
// already transformed into the odometry frame (keyframe poses are fixed once made), in one
// flat array: slot k owns entries [k * max_surface_points, (k + 1) * max_surface_points).
#include <cstdint>
#include <span>
#include <vector>

#include "cfear/se2.hpp"
#include "cfear/surface_points.hpp"

namespace cfear {

class KeyframeWindow {
 public:
  KeyframeWindow(std::uint32_t window, std::uint32_t max_surface_points);

  void clear() noexcept;
  // Makes `points` (in the frame of `pose`) a keyframe, replacing the oldest when full.
  void add(const SE2& pose, std::span<const SurfacePoint> points) noexcept;

  std::uint32_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  const SE2& latest_pose() const noexcept { return poses_[latest_]; }
  // Bumped by every add()/clear(): lets the registration rebuild its target only on change.
  std::uint64_t version() const noexcept { return version_; }

  std::uint32_t slots() const noexcept { return window_; }
  std::uint32_t slot_capacity() const noexcept { return capacity_; }
  std::uint32_t slot_count(std::uint32_t slot) const noexcept { return counts_[slot]; }
  std::span<const SurfacePoint> all_points() const noexcept { return points_; }

 private:
  std::uint32_t window_;
  std::uint32_t capacity_;
  std::uint32_t size_ = 0;
  std::uint32_t latest_ = 0;
  std::uint64_t version_ = 0;
  std::vector<SE2> poses_;
  std::vector<std::uint32_t> counts_;
  std::vector<SurfacePoint> points_;
};

}  // namespace cfear
