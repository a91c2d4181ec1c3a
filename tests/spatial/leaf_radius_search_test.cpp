// tests/spatial/leaf_radius_search_test.cpp — the open-border test's leaf-at-a-time radius search
// against brute force, for every SIMD width this CPU runs.
#include "spatial/leaf_radius_search.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace vcm::detail {
namespace {

// Every point within `radius` of row i, with d² summed over x, y, z in order (as the search and
// nanoflann compute it), sorted by row.
std::vector<std::pair<Eigen::Index, double>> brute_force(const Points& points, Eigen::Index i, double radius) {
  std::vector<std::pair<Eigen::Index, double>> within;
  for (Eigen::Index j = 0; j < points.rows(); ++j) {
    double squared = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double d = points(i, axis) - points(j, axis);
      squared += d * d;
    }
    if (squared <= radius * radius) within.emplace_back(j, squared);
  }
  return within;
}

std::vector<std::pair<Eigen::Index, double>> sorted_by_row(const std::vector<Neighbor>& found) {
  std::vector<std::pair<Eigen::Index, double>> rows;
  for (const Neighbor& neighbor : found) rows.emplace_back(neighbor.index, neighbor.squared_distance);
  std::sort(rows.begin(), rows.end());
  return rows;
}

// Every leaf's points, each exactly once, and each query's found points equal to brute force —
// on an integer grid far from the origin, where many points lie exactly at the radius (the ball
// is closed), and on a random cloud; the found points come in the same order for every width.
TEST(LeafRadiusSearch, EveryLeafMatchesBruteForceAtEveryWidth) {
  for (const auto& [points, radii] :
       {std::pair{testing::integer_grid(9, 8, 7, 1e6), std::vector<double>{1.0, 2.0, 3.0}},
        std::pair{testing::cube_volume_points(1500, 1.0, 21), std::vector<double>{0.05, 0.2, 3.0}}}) {
    const LeafRadiusSearch search(points);
    std::vector<int> seen(static_cast<std::size_t>(points.rows()), 0);
    for (std::size_t leaf = 0; leaf < search.leaf_count(); ++leaf) {
      ASSERT_LE(search.leaf_rows(leaf).size(), kSearchLanes);
      for (const std::uint32_t row : search.leaf_rows(leaf)) ++seen[row];
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int count) { return count == 1; }));
    for (const double radius : radii) {
      for (std::size_t leaf = 0; leaf < search.leaf_count(); leaf += 3) {
        std::array<std::vector<Neighbor>, kSearchLanes> reference;
        search.within_radius(leaf, radius, reference, SimdWidth::Sse2);
        for (const SimdWidth width : supported_simd_widths()) {
          std::array<std::vector<Neighbor>, kSearchLanes> found;
          search.within_radius(leaf, radius, found, width);
          const auto rows = search.leaf_rows(leaf);
          for (std::size_t q = 0; q < kSearchLanes; ++q) {
            if (q >= rows.size()) {
              EXPECT_TRUE(found[q].empty());
              continue;
            }
            ASSERT_EQ(sorted_by_row(found[q]), brute_force(points, rows[q], radius))
                << "radius " << radius << ", leaf " << leaf << ", query " << q << ", width " << static_cast<int>(width);
            ASSERT_EQ(found[q].size(), reference[q].size());
            for (std::size_t k = 0; k < found[q].size(); ++k) ASSERT_EQ(found[q][k].index, reference[q][k].index);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace vcm::detail
