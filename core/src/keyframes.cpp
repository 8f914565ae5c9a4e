#include "cfear/keyframes.hpp"

#include <algorithm>

namespace cfear {

KeyframeWindow::KeyframeWindow(std::uint32_t window, std::uint32_t max_surface_points)
    : window_(std::max<std::uint32_t>(window, 1)),
      capacity_(max_surface_points),
      poses_(window_),
      counts_(window_, 0),
      points_(static_cast<std::size_t>(window_) * max_surface_points) {}

void KeyframeWindow::clear() noexcept {
  size_ = 0;
  latest_ = 0;
  std::fill(counts_.begin(), counts_.end(), 0U);
  ++version_;
}

void KeyframeWindow::add(const SE2& pose, std::span<const SurfacePoint> points) noexcept {
  const std::uint32_t slot = size_ == 0 ? 0 : (latest_ + 1) % window_;
  const Eigen::Matrix2d r = pose.R();
  const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(points.size(), capacity_));
  SurfacePoint* dst = points_.data() + static_cast<std::size_t>(slot) * capacity_;
  for (std::uint32_t i = 0; i < n; ++i) {
    const SurfacePoint& s = points[i];
    dst[i] = s;
    dst[i].mean = pose * s.mean;
    dst[i].normal = r * s.normal;
    dst[i].covariance = r * s.covariance * r.transpose();
  }
  poses_[slot] = pose;
  counts_[slot] = n;
  latest_ = slot;
  size_ = std::min(size_ + 1, window_);
  ++version_;
}

}  // namespace cfear
