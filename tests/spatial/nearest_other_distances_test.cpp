// tests/spatial/nearest_other_distances_test.cpp — each point's distance to its nearest other
// point (the size of the Delaunay stage's perturbation) against brute force, bit for bit.
#include "spatial/nearest_other_distances.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace vcm::detail {
namespace {

// min over j ≠ i of the squared distance summed over x, y, z in order, then its square root.
std::vector<double> brute_force(const Points& points) {
  std::vector<double> nearest(static_cast<std::size_t>(points.rows()), 0.0);
  if (points.rows() < 2) return nearest;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double closest = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < points.rows(); ++j) {
      if (j == i) continue;
      double squared = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double d = points(i, axis) - points(j, axis);
        squared += d * d;
      }
      closest = std::min(closest, squared);
    }
    nearest[static_cast<std::size_t>(i)] = std::sqrt(closest);
  }
  return nearest;
}

// A grid far from the origin (every point has several nearest at exactly the same distance), a
// random volume, a sphere, and a cloud of two clusters 1e6 apart with an isolated point between
// them (leaves whose reach must grow from the guess of the leaf before).
TEST(NearestOtherDistances, EqualBruteForceBitForBit) {
  Points clusters(301, 3);
  clusters.topRows(150) = testing::cube_volume_points(150, 1e-3, 5);
  clusters.middleRows(150, 150) = testing::cube_volume_points(150, 1e-3, 6).rowwise() + Eigen::RowVector3d(1e6, 0.0, 0.0);
  clusters.row(300) = Eigen::RowVector3d(5e5, 3.0, -2.0);
  for (const Points& points : {testing::integer_grid(9, 8, 7, 1e6), testing::cube_volume_points(2000, 1.0, 21),
                               testing::sphere_points(1500, 1.0, 4), clusters}) {
    const std::vector<double> expected = brute_force(points);
    const std::vector<double> found = nearest_other_distances(points);
    ASSERT_EQ(found.size(), expected.size());
    for (std::size_t i = 0; i < found.size(); ++i) ASSERT_EQ(found[i], expected[i]) << "row " << i;
  }
}

TEST(NearestOtherDistances, TwoPointsAndOne) {
  Points two(2, 3);
  two << 0.0, 0.0, 0.0, 3.0, 4.0, 0.0;
  EXPECT_EQ(nearest_other_distances(two), (std::vector<double>{5.0, 5.0}));
  EXPECT_EQ(nearest_other_distances(two.topRows(1)), (std::vector<double>{0.0}));
}

}  // namespace
}  // namespace vcm::detail
