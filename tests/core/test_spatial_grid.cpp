// The fixed-capacity neighbour grid finds exactly the points a brute-force search finds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cfear/spatial_grid.hpp"
#include "synthetic_world.hpp"

using namespace cfear;

TEST_CASE("grid radius queries match brute force, across rebuilds", "[grid]") {
  synth::Rng rng(3);
  SpatialGrid grid(500, 500);
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 500; ++i) pts.emplace_back(rng.uniform(-50, 50), rng.uniform(-50, 50));
    const double cell = 2.0 + round;
    grid.clear(cell);
    for (std::uint32_t i = 0; i < pts.size(); ++i) REQUIRE(grid.insert(i, pts[i]));
    grid.build();
    std::size_t listed = 0;  // every point is in exactly one occupied cell
    for (std::uint32_t c = 0; c < grid.occupied_cells(); ++c) listed += grid.cell_points(c).size();
    CHECK(listed == pts.size());
    for (int q = 0; q < 50; ++q) {
      const Eigen::Vector2d c(rng.uniform(-55, 55), rng.uniform(-55, 55));
      const double r = cell * (q % 2 == 0 ? 1.0 : 2.0);
      std::vector<std::uint32_t> found;
      grid.for_each_near(c, r, [&](std::uint32_t i) {
        if ((pts[i] - c).norm() <= r) found.push_back(i);
      });
      std::vector<std::uint32_t> brute;
      for (std::uint32_t i = 0; i < pts.size(); ++i) {
        if ((pts[i] - c).norm() <= r) brute.push_back(i);
      }
      std::sort(found.begin(), found.end());
      CHECK(found == brute);
      // The same query as runs of the grouped order (what the registration reads its packed
      // candidates by) finds the same points.
      std::vector<std::uint32_t> by_run;
      const auto grouped = grid.grouped();
      grid.for_each_near_run(c, r, [&](std::uint32_t first, std::uint32_t last) {
        REQUIRE(first <= last);
        REQUIRE(last <= grouped.size());
        for (std::uint32_t k = first; k < last; ++k) {
          if ((pts[grouped[k]] - c).norm() <= r) by_run.push_back(grouped[k]);
        }
      });
      std::sort(by_run.begin(), by_run.end());
      CHECK(by_run == brute);
    }
    // The grouped order holds every inserted index once.
    std::vector<std::uint32_t> all(grid.grouped().begin(), grid.grouped().end());
    std::sort(all.begin(), all.end());
    CHECK(all.size() == pts.size());
    CHECK(std::adjacent_find(all.begin(), all.end()) == all.end());
  }
}

TEST_CASE("grid refuses indices and cells beyond its capacity", "[grid]") {
  SpatialGrid grid(4, 2);
  grid.clear(1.0);
  CHECK(grid.insert(0, {0.5, 0.5}));
  CHECK(grid.insert(1, {0.6, 0.5}));  // same cell
  CHECK(grid.insert(2, {5.5, 0.5}));  // second cell
  CHECK_FALSE(grid.insert(3, {9.5, 0.5}));  // third cell: full
  CHECK_FALSE(grid.insert(4, {0.5, 0.5}));  // index out of range
  CHECK(grid.occupied_cells() == 2);
  grid.clear(1.0);
  CHECK(grid.occupied_cells() == 0);
  CHECK(grid.insert(3, {1e300, -1e300}));  // wild coordinates are clamped, not UB
  CHECK(grid.insert(2, {std::nan(""), 0.0}));
  grid.clear(1.0);
  int visited = 0;
  grid.for_each_near({0.5, 0.5}, 1.0, [&](std::uint32_t) { ++visited; });
  CHECK(visited == 0);
  // Inserted but not built yet: queries see nothing (no stale cell ranges).
  REQUIRE(grid.insert(0, {0.5, 0.5}));
  grid.for_each_near({0.5, 0.5}, 1.0, [&](std::uint32_t) { ++visited; });
  CHECK(visited == 0);
  CHECK(grid.cell_points(0).empty());
  CHECK(grid.grouped().empty());
  grid.build();
  CHECK(grid.grouped().size() == 1);
  grid.for_each_near({0.5, 0.5}, 1.0, [&](std::uint32_t) { ++visited; });
  CHECK(visited == 1);
  CHECK(grid.cell_points(0).size() == 1);
}
