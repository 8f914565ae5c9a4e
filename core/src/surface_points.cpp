#include "cfear/surface_points.hpp"

#include <algorithm>
#include <cmath>

namespace cfear {

Eigen2 eigen_symmetric(const Eigen::Matrix2d& m) noexcept {
  const double a = m(0, 0);
  const double b = 0.5 * (m(0, 1) + m(1, 0));
  const double c = m(1, 1);
  const double half_trace = 0.5 * (a + c);
  const double root = std::hypot(0.5 * (a - c), b);
  Eigen2 e;
  e.lambda_min = half_trace - root;
  e.lambda_max = half_trace + root;
  // (A - l I) v = 0: both rows give a candidate; the longer is the better conditioned one.
  const Eigen::Vector2d v1(b, e.lambda_min - a);
  const Eigen::Vector2d v2(e.lambda_min - c, b);
  const Eigen::Vector2d v = v1.squaredNorm() >= v2.squaredNorm() ? v1 : v2;
  const double n = v.norm();
  if (n > 1e-300 && std::isfinite(n)) {
    e.v_min = v / n;
  } else {
    e.v_min = a <= c ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY();
  }
  return e;
}

bool fit_surface_point(std::span<const Point2> points, std::span<const std::uint32_t> indices,
                       const SurfaceParams& params, double weight_offset, SurfacePoint& out) noexcept {
  if (indices.size() < params.min_points || indices.empty()) return false;
  // One pass of weighted moments, taken about the first point so that the covariance
  // (second moment minus squared mean) does not lose digits far from the sensor.
  const double ox = points[indices[0]].x;
  const double oy = points[indices[0]].y;
  double w0 = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0, st = 0.0;
  for (const std::uint32_t i : indices) {
    const Point2& p = points[i];
    const double w = weight_offset < 0.0 ? 1.0 : std::max(static_cast<double>(p.intensity) - weight_offset, 0.0);
    const double dx = p.x - ox;
    const double dy = p.y - oy;
    w0 += w;
    sx += w * dx;
    sy += w * dy;
    sxx += w * dx * dx;
    sxy += w * dx * dy;
    syy += w * dy * dy;
    st += w * static_cast<double>(p.time_offset_s);
  }
  if (!(w0 > 0.0)) return false;
  const double mx = sx / w0;
  const double my = sy / w0;
  Eigen::Matrix2d cov;
  cov(0, 0) = sxx / w0 - mx * mx;
  cov(0, 1) = sxy / w0 - mx * my;
  cov(1, 1) = syy / w0 - my * my;
  cov(1, 0) = cov(0, 1);
  const Eigen::Vector2d mean(ox + mx, oy + my);
  const Eigen2 e = eigen_symmetric(cov);
  if (!(e.lambda_min > 0.0) || !(e.lambda_max > 0.0)) return false;
  const double condition = e.lambda_max / e.lambda_min;
  if (!(condition <= params.max_condition) || !(e.lambda_min * e.lambda_max > params.min_determinant)) return false;
  out.mean = mean;
  out.normal = e.v_min.dot(-mean) >= 0.0 ? e.v_min : Eigen::Vector2d(-e.v_min);
  out.covariance = cov;
  out.planarity = std::log1p(0.5 * condition);
  out.count = static_cast<std::uint32_t>(indices.size());
  out.time_offset_s = st / w0;
  return true;
}

SurfacePointExtractor::SurfacePointExtractor(std::uint32_t max_points, std::uint32_t max_surface_points)
    : leaf_grid_(max_points, max_points),
      search_grid_(max_points, max_points),
      grouped_(max_points),
      neighbours_(max_points) {
  (void)max_surface_points;
}

std::uint32_t SurfacePointExtractor::run(std::span<const Point2> points, const SurfaceParams& params,
                                         double z_min, std::span<SurfacePoint> out) noexcept {
  const double r = params.resolution_m;
  const double leaf = r / params.downsample_factor;
  const auto n = static_cast<std::uint32_t>(std::min(points.size(), neighbours_.size()));
  search_grid_.clear(r);
  for (std::uint32_t i = 0; i < n; ++i) search_grid_.insert(i, {points[i].x, points[i].y});
  search_grid_.build();
  const auto order = search_grid_.grouped();
  for (std::size_t k = 0; k < order.size(); ++k) grouped_[k] = points[order[k]];
  const bool same_grid = leaf == r;
  if (!same_grid) {
    leaf_grid_.clear(leaf);
    for (std::uint32_t i = 0; i < n; ++i) leaf_grid_.insert(i, {points[i].x, points[i].y});
    leaf_grid_.build();
  }
  const SpatialGrid& leaves = same_grid ? search_grid_ : leaf_grid_;
  const double weight_offset = params.intensity_weighting ? std::max(z_min, 0.0) : -1.0;
  const double r2 = r * r;

  std::uint32_t produced = 0;
  for (std::uint32_t c = 0; c < leaves.occupied_cells() && produced < out.size(); ++c) {
    // Centre of the search: centroid of the cell's points.
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    const auto in_cell = leaves.cell_points(c);
    for (const std::uint32_t i : in_cell) centre += Eigen::Vector2d(points[i].x, points[i].y);
    centre /= static_cast<double>(in_cell.size());
    std::uint32_t m = 0;
    search_grid_.for_each_near_run(centre, r, [&](std::uint32_t first, std::uint32_t last) {
      for (std::uint32_t k = first; k < last; ++k) {
        const double dx = grouped_[k].x - centre.x();
        const double dy = grouped_[k].y - centre.y();
        if (dx * dx + dy * dy <= r2) neighbours_[m++] = k;
      }
    });
    if (fit_surface_point(grouped_, {neighbours_.data(), m}, params, weight_offset, out[produced])) ++produced;
  }
  return produced;
}

}  // namespace cfear
