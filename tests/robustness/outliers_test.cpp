// tests/robustness/outliers_test.cpp — Lemma 5.2 of the paper: samples farther than 2R from the
// cloud C do not change the convolved VCM on C when the convolution radius r is below R.
//
// Why it holds: for p ∈ C, x ∈ B(p,R) and an outlier o with d(o,C) > 2R,
// |x − o| ≥ |o − p| − |x − p| > 2R − R = R ≥ |x − p|, so o's bisector misses B(p,R) and
// Vor_{C∪O}(p) ∩ B(p,R) = Vor_C(p) ∩ B(p,R): V(p) is unchanged (eq. 2.1). The ball B(p,r), r < R,
// holds no outlier, so the sum of eq. 2.2 runs over the same samples.
//
// How exact: to 1e-12 relative (Frobenius norm, per point) where no cube is cut, and to the
// integrator's accuracy where one is; not bitwise. compute_vcm clips the cube [−R,R]³ around p
// (voronoi_covariance.h), which reaches √3·R from p, beyond the ball, and
//  - the Delaunay neighbour lists change with the outliers (an outlier can remove a Delaunay edge
//    between two samples), so the same cell is clipped in another order, and its vertices are
//    rounded differently (measured: 1e-15); the convolution's range-sum tree (convolve.h) holds
//    the outliers too and groups the same additions differently (4e-16). With every outlier
//    farther than 2√3·R from the cloud this is all, and 1e-12 is asked for.
//  - an outlier between 2R and 2√3·R cuts the cube outside the ball. cell ∩ ball is the same set,
//    but the polytope has other faces, and the integration (cell_second_moment.h: closed form,
//    or Gauss–Legendre where the closed form's terms would cancel) goes through them, so V(p)
//    moves by the integrator's error: measured 1.6e-10 when every cell took the quadrature,
//    where the value without outliers was itself 1.7e-10 from the slicing reference
//    (tests/support/reference_vcm.h) and the value with them 2e-11. This band is held to 1e-9:
//    the integrator's accuracy, not rounding.
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vcm {
namespace {

double relative_error(const Covariance& value, const Covariance& expected) {
  return (value - expected).norm() / expected.norm();
}

// The smallest distance from `point` to a row of `cloud` (brute force: the check must not
// depend on the kd-tree it is testing).
double distance_to_cloud(const Points& cloud, const Eigen::RowVector3d& point) {
  return std::sqrt((cloud.rowwise() - point).rowwise().squaredNorm().minCoeff());
}

// `count` outliers around the unit sphere, half inside it and half outside, each at a distance
// from the cloud between near·R and far·R (checked by brute force).
Points outliers_in_band(const Points& cloud, double offset_radius, double near, double far,
                        int count, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(near, far);
  Points outliers(count, 3);
  int drawn = 0;
  for (int attempts = 0; drawn < count && attempts < 100 * count; ++attempts) {
    const Eigen::RowVector3d direction =
        Eigen::RowVector3d(normal(generator), normal(generator), normal(generator)).normalized();
    const double gap = offset_radius * uniform(generator);
    const double radius = drawn % 2 == 0 ? 1.0 + gap : 1.0 - gap;
    const Eigen::RowVector3d candidate = radius * direction;
    const double distance = distance_to_cloud(cloud, candidate);
    if (distance <= near * offset_radius || distance >= far * offset_radius) continue;
    outliers.row(drawn++) = candidate;
  }
  outliers.conservativeResize(drawn, 3);  // fewer than count if the band is too thin
  return outliers;
}

struct Band {
  const char* name;
  double near, far;  // outliers at a distance in (near·R, far·R) from the cloud
  double tolerance;  // on the relative change of V(p) and of the convolved VCM
};

TEST(Outliers, FarOutliersLeaveTheConvolvedVcmUnchanged) {
  const double R = 0.2;   // offset radius; 2√3·R < 1, so both bands have room inside the sphere
  const double r = 0.15;  // convolution radius, r < R
  const Points cloud = testing::sphere_points(2000, 1.0, 17);
  const double cube_reach = 2.0 * std::sqrt(3.0);
  const Band bands[] = {
      {"beyond 2√3·R: no cube is cut", cube_reach * 1.001, 4.0, 1e-12},
      {"between 2R and 2√3·R: cubes are cut outside the ball", 2.0 * 1.001, cube_reach, 1e-9},
  };
  for (const Band& band : bands) {
    SCOPED_TRACE(band.name);
    const Points outliers = outliers_in_band(cloud, R, band.near, band.far, 400, 23);
    ASSERT_EQ(outliers.rows(), 400);
    Points with_outliers(cloud.rows() + outliers.rows(), 3);
    with_outliers << cloud, outliers;
    for (const CellMethod method : {CellMethod::Delaunay, CellMethod::Certified}) {
      SCOPED_TRACE(method == CellMethod::Delaunay ? "Delaunay cells" : "certified cells");
      const CovarianceList clean = compute_vcm(cloud, R, {.cell_method = method});
      const CovarianceList noisy = compute_vcm(with_outliers, R, {.cell_method = method});
      double worst_raw = 0.0;
      for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        worst_raw = std::max(worst_raw, relative_error(noisy[k], clean[k]));
      }
      EXPECT_LT(worst_raw, band.tolerance) << "V(p) of eq. 2.1 changed";
      for (const Kernel kernel : {Kernel::Ball, Kernel::Hat}) {
        SCOPED_TRACE(kernel == Kernel::Ball ? "ball kernel" : "hat kernel");
        const CovarianceList clean_convolved = convolve(cloud, clean, r, {.kernel = kernel});
        CovarianceList noisy_convolved = convolve(with_outliers, noisy, r, {.kernel = kernel});
        noisy_convolved.resize(static_cast<std::size_t>(cloud.rows()));  // the rows of C
        double worst = 0.0;
        for (std::size_t k = 0; k < clean_convolved.size(); ++k)
          worst = std::max(worst, relative_error(noisy_convolved[k], clean_convolved[k]));
        EXPECT_LT(worst, band.tolerance);
        std::printf("[ outliers ] %s, %s cells, %s kernel: worst relative change V %.1e, convolved %.1e\n",
                    band.near > 2.5 ? "beyond 2√3R" : "2R..2√3R",
                    method == CellMethod::Delaunay ? "Delaunay" : "certified",
                    kernel == Kernel::Ball ? "ball" : "hat", worst_raw, worst);
        // The normals follow: the same unit vectors up to that error.
        const Analysis clean_analysis = analyze(cloud, clean_convolved);
        const Analysis noisy_analysis = analyze(cloud, noisy_convolved);
        for (Eigen::Index i = 0; i < cloud.rows(); ++i)
          ASSERT_GT(std::abs(clean_analysis.normals.row(i).dot(noisy_analysis.normals.row(i))), 1.0 - 1e-9) << i;
      }
    }
  }
}

// The converse, so that the test above cannot pass vacuously: an outlier at 1.5R does change V
// on the samples next to it.
TEST(Outliers, AnOutlierCloserThanTwoRChangesTheVcm) {
  const double R = 0.2;
  const Points cloud = testing::sphere_points(2000, 1.0, 17);
  Points with_outlier(cloud.rows() + 1, 3);
  with_outlier << cloud, (1.0 + 1.5 * R) * cloud.row(0) / cloud.row(0).norm();
  const CovarianceList clean = compute_vcm(cloud, R);
  const CovarianceList noisy = compute_vcm(with_outlier, R);
  EXPECT_GT(relative_error(noisy[0], clean[0]), 1e-3);
}

}  // namespace
}  // namespace vcm
