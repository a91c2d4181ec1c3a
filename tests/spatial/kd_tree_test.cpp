// tests/spatial/kd_tree_test.cpp — KdTree's queries against brute force.
#include "vcm/spatial/kd_tree.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace vcm {
namespace {

// within_radius is the closed ball |p − q| ≤ radius: on an integer grid (exact squared
// distances), far from the origin as LiDAR is, the points exactly at the radius are included.
TEST(KdTree, WithinRadiusIsClosedOnAGrid) {
  for (const double shift : {0.0, 1e6}) {
    const Points points = testing::integer_grid(10, 10, 10, shift);
    const KdTree tree(points);
    std::vector<Neighbor> found;
    for (const double radius : {1.0, 2.0, 3.0}) {
      for (Eigen::Index i = 0; i < points.rows(); i += 7) {
        tree.within_radius(points.row(i).transpose(), radius, found);
        std::vector<Eigen::Index> rows;
        for (const Neighbor& neighbor : found) rows.push_back(neighbor.index);
        std::sort(rows.begin(), rows.end());
        std::vector<Eigen::Index> expected;
        for (Eigen::Index j = 0; j < points.rows(); ++j)
          if ((points.row(j) - points.row(i)).squaredNorm() <= radius * radius) expected.push_back(j);
        ASSERT_EQ(rows, expected) << "shift " << shift << ", radius " << radius << ", point " << i;
      }
    }
  }
}

TEST(KdTree, NearestMatchesBruteForce) {
  const Points points = testing::cube_volume_points(2000, 1.0, 21);
  const KdTree tree(points);
  std::vector<Neighbor> found;
  for (Eigen::Index i = 0; i < points.rows(); i += 37) {
    tree.nearest(points.row(i).transpose(), 12, found);
    std::vector<double> distances;
    for (Eigen::Index j = 0; j < points.rows(); ++j) distances.push_back((points.row(j) - points.row(i)).squaredNorm());
    std::sort(distances.begin(), distances.end());
    ASSERT_EQ(found.size(), 12u);
    for (std::size_t k = 0; k < found.size(); ++k) EXPECT_DOUBLE_EQ(found[k].squared_distance, distances[k]) << i;
  }
}

}  // namespace
}  // namespace vcm
