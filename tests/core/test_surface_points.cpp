// Oriented surface points: closed-form eigen-decomposition, normals of points on a known
// line, orientation towards the sensor and the rejection rules.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <vector>

#include "cfear/surface_points.hpp"

using namespace cfear;

TEST_CASE("closed-form 2x2 eigen-decomposition", "[surface]") {
  Eigen::Matrix2d m;
  m << 4.0, 1.0, 1.0, 2.0;
  const Eigen2 e = eigen_symmetric(m);
  CHECK(e.lambda_min == Approx(3.0 - std::sqrt(2.0)));
  CHECK(e.lambda_max == Approx(3.0 + std::sqrt(2.0)));
  const Eigen::Vector2d r = m * e.v_min - e.lambda_min * e.v_min;
  CHECK(r.norm() < 1e-12);
  CHECK(e.v_min.norm() == Approx(1.0));
  const Eigen2 d = eigen_symmetric(Eigen::Vector2d(1.0, 5.0).asDiagonal());
  CHECK(std::abs(d.v_min.x()) == Approx(1.0));
  CHECK(d.lambda_min == Approx(1.0));
}

TEST_CASE("normal of points on a known line points towards the sensor", "[surface]") {
  // A wall y = 0.5 x + 10, 20 points on a 3 m stretch with a small perpendicular jitter.
  std::vector<Point2> pts;
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 0.5).normalized();
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  for (int i = 0; i < 10; ++i) {
    const double s = -1.5 + 0.3 * i;
    for (const double jitter : {0.02, -0.02}) {  // symmetric about the line
      const Eigen::Vector2d p = Eigen::Vector2d(0.0, 10.0) + s * dir + jitter * nrm;
      pts.push_back({p.x(), p.y(), 100.0F});
    }
  }
  std::vector<std::uint32_t> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0U);
  SurfaceParams params;
  SurfacePoint sp;
  REQUIRE(fit_surface_point(pts, idx, params, -1.0, sp));
  CHECK(sp.count == 20);
  // Normal perpendicular to the line, on the sensor's (origin's) side: n . (0 - mean) > 0.
  CHECK(std::abs(sp.normal.dot(dir)) < 1e-9);
  CHECK(sp.normal.dot(-sp.mean) > 0.0);
  CHECK(sp.normal.x() == Approx(-nrm.x() > 0 ? -nrm.x() : nrm.x()).margin(1e-9));
  CHECK(sp.mean.y() == Approx(10.0 + 0.5 * sp.mean.x()).margin(1e-9));
  CHECK(sp.planarity > 1.0);
}

TEST_CASE("surface point rejection rules", "[surface]") {
  SurfaceParams params;
  SurfacePoint sp;
  std::vector<Point2> pts;
  for (int i = 0; i < 5; ++i) pts.push_back({0.3 * i, 0.1 * (i % 2), 100.0F});
  std::vector<std::uint32_t> idx{0, 1, 2, 3, 4};
  CHECK_FALSE(fit_surface_point(pts, idx, params, -1.0, sp));  // 5 < 6 points
  pts.push_back({1.5, 0.0, 100.0F});
  idx.push_back(5);
  CHECK(fit_surface_point(pts, idx, params, -1.0, sp));
  // Perfectly collinear: lambda_min = 0 -> rejected.
  std::vector<Point2> line;
  for (int i = 0; i < 8; ++i) line.push_back({1.0 * i, 2.0, 100.0F});
  std::vector<std::uint32_t> all(8);
  std::iota(all.begin(), all.end(), 0U);
  CHECK_FALSE(fit_surface_point(line, all, params, -1.0, sp));
  // Nearly collinear: condition > 1e4 -> rejected; allowed with a looser limit.
  for (int i = 0; i < 8; ++i) line[static_cast<std::size_t>(i)].y = 2.0 + (i % 2 == 0 ? 1e-3 : -1e-3);
  CHECK_FALSE(fit_surface_point(line, all, params, -1.0, sp));
  SurfaceParams loose = params;
  loose.max_condition = 1e8;
  loose.min_determinant = 0.0;
  CHECK(fit_surface_point(line, all, loose, -1.0, sp));
  // Tiny cluster: determinant below 1e-5 -> rejected.
  std::vector<Point2> tiny;
  for (int i = 0; i < 8; ++i) tiny.push_back({1e-3 * (i % 3), 1e-3 * (i % 2), 100.0F});
  CHECK_FALSE(fit_surface_point(tiny, all, params, -1.0, sp));
  // Intensity weighting: all at z_min -> zero weight -> rejected.
  std::vector<Point2> dim = pts;
  for (auto& p : dim) p.intensity = 60.0F;
  CHECK_FALSE(fit_surface_point(dim, idx, params, 60.0, sp));
}

TEST_CASE("intensity weighting pulls the mean towards strong points", "[surface]") {
  std::vector<Point2> pts;
  for (int i = 0; i < 6; ++i) pts.push_back({10.0 + 0.2 * i, 0.3 * (i % 2), 70.0F});
  pts[5].intensity = 160.0F;  // w = 100 vs 10
  std::vector<std::uint32_t> idx{0, 1, 2, 3, 4, 5};
  SurfaceParams params;
  SurfacePoint plain;
  SurfacePoint weighted;
  REQUIRE(fit_surface_point(pts, idx, params, -1.0, plain));
  REQUIRE(fit_surface_point(pts, idx, params, 60.0, weighted));
  CHECK(plain.mean.x() == Approx(10.5));
  CHECK(weighted.mean.x() == Approx((10.0 + 10.2 + 10.4 + 10.6 + 10.8) * 10 / 150.0 + 11.0 * 100 / 150.0));
}

TEST_CASE("extractor makes surface points along walls and none from sparse noise", "[surface]") {
  std::vector<Point2> pts;
  // Wall x = 20 from y = -10 to 10, two points per 0.1 m (radial thickness 0.1 m).
  for (int i = 0; i <= 200; ++i) {
    pts.push_back({20.0, -10.0 + 0.1 * i, 100.0F});
    pts.push_back({20.1, -10.0 + 0.1 * i, 100.0F});
  }
  // Sparse isolated points, 30 m apart: never 6 within r.
  for (int i = 0; i < 10; ++i) pts.push_back({-50.0 + 30.0 * (i % 4), -60.0 + 30.0 * (i / 4), 100.0F});
  SurfaceParams params;
  SurfacePointExtractor ex(static_cast<std::uint32_t>(pts.size()), 256);
  std::vector<SurfacePoint> out(256);
  const auto n = ex.run(pts, params, 60.0, out);
  REQUIRE(n >= 5);
  for (std::uint32_t i = 0; i < n; ++i) {
    CHECK(out[i].mean.x() == Approx(20.05).margin(0.01));
    CHECK(out[i].normal.x() == Approx(-1.0).margin(1e-6));  // towards the sensor at the origin
  }
  // Output capacity is honoured.
  std::vector<SurfacePoint> small(2);
  CHECK(ex.run(pts, params, 60.0, small) == 2);
}
