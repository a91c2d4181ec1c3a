// tests/covariance/convolve_test.cpp — the range-sum tree and the kernels against brute force.
#include "vcm/covariance/convolve.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace vcm {
namespace {

// Random SPD matrices so that every entry matters.
CovarianceList random_matrices(std::size_t count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  CovarianceList matrices(count);
  for (Covariance& m : matrices) {
    Eigen::Matrix3d a;
    for (int k = 0; k < 9; ++k) a.data()[k] = uniform(generator);
    m = a * a.transpose();
  }
  return matrices;
}

Covariance brute_force(const Points& points, const CovarianceList& vcm, Eigen::Index i, double r, Kernel kernel) {
  Covariance sum = Covariance::Zero();
  for (Eigen::Index j = 0; j < points.rows(); ++j) {
    const double distance = (points.row(j) - points.row(i)).norm();
    if (kernel == Kernel::Ball && distance <= r) sum += vcm[j];
    if (kernel == Kernel::Hat && distance < r) sum += (1.0 - distance / r) * vcm[j];
  }
  return sum;
}

TEST(Convolve, BallAndHatMatchBruteForce) {
  const Points points = testing::cube_volume_points(3000, 1.0, 3);
  const CovarianceList vcm = random_matrices(3000, 4);
  for (const Kernel kernel : {Kernel::Ball, Kernel::Hat}) {
    for (const double r : {0.05, 0.3, 1.5, 10.0}) {
      SCOPED_TRACE(r);
      const CovarianceList convolved = convolve(points, vcm, r, {.kernel = kernel});
      for (Eigen::Index i = 0; i < points.rows(); i += 37) {
        const Covariance expected = brute_force(points, vcm, i, r, kernel);
        EXPECT_LE((convolved[i] - expected).norm(), 1e-12 * (1.0 + expected.norm())) << i;
      }
    }
  }
}

// Points exactly at distance r from a query: an integer grid, where every squared distance is
// exact, so the ball B(x, r) is closed without rounding doubt; shifted to 1e6 as LiDAR is.
TEST(Convolve, BallIsClosedOnAGridFarFromTheOrigin) {
  for (const double shift : {0.0, 1e6}) {
    const Points points = testing::integer_grid(12, 12, 3, shift);
    const CovarianceList vcm = random_matrices(static_cast<std::size_t>(points.rows()), 12);
    for (const double r : {1.0, 2.0, 3.0}) {
      SCOPED_TRACE(::testing::Message() << "shift " << shift << ", r " << r);
      const CovarianceList convolved = convolve(points, vcm, r);
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        Covariance expected = Covariance::Zero();
        int inside = 0;
        for (Eigen::Index j = 0; j < points.rows(); ++j)
          if ((points.row(j) - points.row(i)).squaredNorm() <= r * r) expected += vcm[j], ++inside;
        ASSERT_LE((convolved[i] - expected).norm(), 1e-12 * expected.norm()) << i << " (" << inside << " inside)";
      }
    }
  }
}

TEST(Convolve, KnnSumsTheKNearest) {
  const Points points = testing::cube_volume_points(500, 1.0, 5);
  const CovarianceList vcm = random_matrices(500, 6);
  const CovarianceList convolved = convolve(points, vcm, 0.0, {.kernel = Kernel::Knn, .neighbor_count = 10});
  for (Eigen::Index i = 0; i < points.rows(); i += 11) {
    std::vector<std::pair<double, Eigen::Index>> by_distance;
    for (Eigen::Index j = 0; j < points.rows(); ++j) by_distance.emplace_back((points.row(j) - points.row(i)).squaredNorm(), j);
    std::sort(by_distance.begin(), by_distance.end());
    Covariance expected = Covariance::Zero();
    for (int k = 0; k < 10; ++k) expected += vcm[by_distance[k].second];
    EXPECT_LE((convolved[i] - expected).norm(), 1e-12 * expected.norm()) << i;
  }
}

TEST(Convolve, ThreadCountAndPointOrder) {
  const Points points = testing::sphere_points(5000, 1.0, 8);
  const CovarianceList vcm = random_matrices(5000, 9);
  const CovarianceList one = convolve(points, vcm, 0.2, {.threads = 1});
  const CovarianceList two = convolve(points, vcm, 0.2, {.threads = 2});
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]);
  // Reversed input order: same sums up to floating-point summation order.
  const Points reversed = points.colwise().reverse();
  const CovarianceList reversed_vcm(vcm.rbegin(), vcm.rend());
  const CovarianceList back = convolve(reversed, reversed_vcm, 0.2);
  for (std::size_t i = 0; i < one.size(); ++i)
    EXPECT_LE((back[one.size() - 1 - i] - one[i]).norm(), 1e-12 * one[i].norm());
}

TEST(Convolve, RejectsBadParameters) {
  const Points points = testing::sphere_points(10, 1.0, 8);
  const CovarianceList vcm = random_matrices(10, 9);
  EXPECT_THROW((void)convolve(points, vcm, 0.0), std::invalid_argument);
  EXPECT_THROW((void)convolve(points, vcm, -2.0), std::invalid_argument);
  EXPECT_THROW((void)convolve(points, random_matrices(9, 1), 1.0), std::invalid_argument);
  EXPECT_THROW((void)convolve(points, vcm, 1.0, {.kernel = Kernel::Knn, .neighbor_count = 0}), std::invalid_argument);
  CovarianceList with_nan = vcm;
  with_nan[3](1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)convolve(points, with_nan, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
