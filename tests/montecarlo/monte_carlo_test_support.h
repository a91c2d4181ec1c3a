// tests/montecarlo/monte_carlo_test_support.h — seeded clouds in R^d and error measures shared by
// the tests/montecarlo/ files.
#pragma once

#include "vcm/montecarlo/points_nd.h"
#include "vcm/types.h"

#include <cmath>
#include <random>

namespace vcm::testing {

/// `count` points uniformly on the sphere of radius `radius` in R^d (normalised Gaussian vectors).
inline PointsNd hypersphere_points(int count, int dimension, double radius, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  PointsNd points(count, dimension);
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < dimension; ++k) points(i, k) = normal(random);
    points.row(i) *= radius / points.row(i).norm();
  }
  return points;
}

inline PointsNd to_nd(const Points& points) { return PointsNd(points); }

inline CovarianceListNd to_nd(const CovarianceList& matrices) {
  CovarianceListNd result(matrices.size());
  for (std::size_t i = 0; i < matrices.size(); ++i) result[i] = matrices[i];
  return result;
}

/// √(Σ_p ‖A(p) − B(p)‖²_F / Σ_p ‖B(p)‖²_F): the relative error of the whole measure.
inline double relative_error(const CovarianceListNd& estimate, const CovarianceListNd& exact) {
  double error = 0.0, size = 0.0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    error += (estimate[i] - exact[i]).squaredNorm();
    size += exact[i].squaredNorm();
  }
  return std::sqrt(error / size);
}

}  // namespace vcm::testing
