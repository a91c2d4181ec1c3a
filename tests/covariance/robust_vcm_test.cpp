// tests/covariance/robust_vcm_test.cpp — the δ-VCM (include/vcm/covariance/robust_vcm.h).
//
// 1. k = 1 is the plain VCM: b(x) is the nearest sample, {δ ≤ R} the offset, so the δ-VCM is a
//    quadrature of eq. 2.1 over the exact cells and must converge to compute_vcm() as the
//    directions grow (the error is printed).
// 2. Outliers uniform in the bounding box (25% of the cloud) ruin the plain VCM's normals on a
//    sphere; with k = 20 the δ-VCM's stay close to the clean cloud's.
// 3. The thread count does not change a bit; bad parameters are refused by name.
#include "vcm/covariance/robust_vcm.h"

#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

namespace vcm {
namespace {
using testing::sphere_points;

double relative_error(const Covariance& value, const Covariance& expected) {
  return (value - expected).norm() / expected.norm();
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

struct Errors {
  double median_cell = 0.0, max_convolved = 0.0;
};

Errors errors_against_exact(const Points& points, double offset_radius, double convolution_radius, double spacing) {
  const CovarianceList exact = compute_vcm(points, offset_radius);
  const CovarianceList quadrature = compute_robust_vcm(
      points, offset_radius, {.neighbor_count = 1, .grid_spacing = spacing});
  const CovarianceList exact_convolved = convolve(points, exact, convolution_radius);
  const CovarianceList quadrature_convolved = convolve(points, quadrature, convolution_radius);
  std::vector<double> cell_errors;
  Errors errors;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    cell_errors.push_back(relative_error(quadrature[i], exact[i]));
    errors.max_convolved = std::max(errors.max_convolved, relative_error(quadrature_convolved[i], exact_convolved[i]));
  }
  errors.median_cell = median(cell_errors);
  return errors;
}

TEST(RobustVcm, OneNeighbourConvergesToTheExactVcm) {
  const Points points = sphere_points(1200, 1.0, 11);
  const double offset_radius = 0.3, convolution_radius = 0.15;
  double previous = 1.0;
  for (const double divisions : {10.0, 20.0, 30.0}) {
    const Errors errors = errors_against_exact(points, offset_radius, convolution_radius, offset_radius / divisions);
    std::printf("[robust_vcm] k = 1, lattice spacing R/%g: median cell error %.3g, worst convolved %.3g\n",
                divisions, errors.median_cell, errors.max_convolved);
    EXPECT_LT(errors.max_convolved, previous);
    previous = errors.max_convolved;
  }
  EXPECT_LT(previous, 0.01);
}

// Mean and 95th percentile of the unoriented angle (degrees) between estimated and radial normals
// on the first `inliers` rows.
std::pair<double, double> sphere_normal_errors(const Points& points, const CovarianceList& vcm, double r, int inliers) {
  const Analysis analysis = analyze(points, convolve(points, vcm, r));
  std::vector<double> angles;
  for (int i = 0; i < inliers; ++i) {
    const double cosine = std::abs(analysis.normals.row(i).dot(points.row(i).normalized()));
    angles.push_back(std::acos(std::min(1.0, cosine)) * 180.0 / std::numbers::pi);
  }
  double mean = 0.0;
  for (const double a : angles) mean += a / static_cast<double>(angles.size());
  std::sort(angles.begin(), angles.end());
  return {mean, angles[static_cast<std::size_t>(0.95 * static_cast<double>(angles.size()))]};
}

TEST(RobustVcm, OutliersInTheBoundingBoxLoseTheirInfluence) {
  const int inliers = 3000, outliers = 750;
  const Points clean = sphere_points(inliers, 1.0, 5);
  Points noisy(inliers + outliers, 3);
  noisy.topRows(inliers) = clean;
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  for (int i = inliers; i < inliers + outliers; ++i) noisy.row(i) << box(generator), box(generator), box(generator);
  const double offset_radius = 0.2, convolution_radius = 0.15;
  const auto [clean_mean, clean_95] = sphere_normal_errors(clean, compute_vcm(clean, offset_radius), convolution_radius, inliers);
  const auto [plain_mean, plain_95] = sphere_normal_errors(noisy, compute_vcm(noisy, offset_radius), convolution_radius, inliers);
  const auto [robust_mean, robust_95] = sphere_normal_errors(
      noisy, compute_robust_vcm(noisy, offset_radius, {.neighbor_count = 20, .grid_spacing = offset_radius / 15}), convolution_radius, inliers);
  std::printf("[robust_vcm] sphere 3000 + 25%% box outliers, normal error mean / 95th (deg): clean VCM %.3f / %.3f, "
              "plain VCM %.3f / %.3f, delta-VCM k=20 %.3f / %.3f\n",
              clean_mean, clean_95, plain_mean, plain_95, robust_mean, robust_95);
  EXPECT_LT(robust_mean, clean_mean + 2.0);
  EXPECT_GT(plain_mean, 2.0 * robust_mean);
}

TEST(RobustVcm, ThreadCountDoesNotChangeTheResult) {
  const Points points = sphere_points(1500, 1.0, 3);
  const CovarianceList one = compute_robust_vcm(points, 0.3, {.grid_spacing = 0.03, .threads = 1});
  const CovarianceList two = compute_robust_vcm(points, 0.3, {.grid_spacing = 0.03, .threads = 2});
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "point " << i;
}

TEST(RobustVcm, BadParametersAreNamed) {
  const Points points = sphere_points(100, 1.0, 3);
  auto message = [&](double R, const RobustVcmOptions& options) {
    try {
      (void)compute_robust_vcm(points, R, options);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(0.3, {.neighbor_count = 0}).find("neighbor_count"), std::string::npos);
  EXPECT_NE(message(0.3, {.neighbor_count = 101}).find("points"), std::string::npos);
  EXPECT_NE(message(-1.0, {}).find("offset_radius"), std::string::npos);
  EXPECT_NE(message(0.3, {.grid_spacing = -1.0}).find("grid_spacing"), std::string::npos);
  EXPECT_NE(message(0.3, {.grid_spacing = 1e-5}).find("grid_spacing"), std::string::npos);
}

}  // namespace
}  // namespace vcm
