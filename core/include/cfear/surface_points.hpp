#pragma once
// Oriented surface points (CFEAR): the filtered points are binned on a grid of leaf r/f;
// around the centroid of every occupied cell, all filtered points within radius r give a
// mean and a covariance; the normal is the eigenvector of the smaller eigenvalue, turned
// towards the sensor (the origin of the point frame). Ill-conditioned cells are dropped.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "cfear/config.hpp"
#include "cfear/motion.hpp"
#include "cfear/spatial_grid.hpp"

namespace cfear {

struct SurfacePoint {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  double planarity = 0.0;   // log(1 + condition / 2), used by the similarity weights
  std::uint32_t count = 0;  // points that contributed
  double time_offset_s = 0.0;  // weighted mean measurement time of its points, minus the reference time
};

// Eigen-decomposition of a symmetric 2x2 matrix in closed form.
struct Eigen2 {
  double lambda_min = 0.0;
  double lambda_max = 0.0;
  Eigen::Vector2d v_min = Eigen::Vector2d::UnitX();  // unit eigenvector of lambda_min
};
Eigen2 eigen_symmetric(const Eigen::Matrix2d& m) noexcept;

// Mean/covariance/normal of one neighbourhood. False when it fails a SurfaceParams test
// (too few points, zero total weight, non-positive eigenvalues, det or condition limits).
// `weight_offset` < 0 disables intensity weighting; otherwise w = max(I - offset, 0).
bool fit_surface_point(std::span<const Point2> points, std::span<const std::uint32_t> indices,
                       const SurfaceParams& params, double weight_offset, SurfacePoint& out) noexcept;

class SurfacePointExtractor {
 public:
  SurfacePointExtractor(std::uint32_t max_points, std::uint32_t max_surface_points);

  // `z_min` is the filter threshold, the offset of the optional intensity weighting.
  std::uint32_t run(std::span<const Point2> points, const SurfaceParams& params, double z_min,
                    std::span<SurfacePoint> out) noexcept;

 private:
  SpatialGrid leaf_grid_;    // cell r/f: one candidate centre per occupied cell
  SpatialGrid search_grid_;  // cell r: radius-r neighbourhoods
  std::vector<Point2> grouped_;  // the points in search_grid_'s grouped order, read contiguously
  std::vector<std::uint32_t> neighbours_;  // positions in grouped_
};

}  // namespace cfear
