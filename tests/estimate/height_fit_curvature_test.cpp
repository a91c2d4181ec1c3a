// tests/estimate/height_fit_curvature_test.cpp — the quadric fit in the VCM's frame against closed
// forms (sphere, cylinder), its reweighting against outliers, its fallback and its determinism.
#include "vcm/estimate/height_fit_curvature.h"

#include "support/analytic_surfaces.h"
#include "support/shapes.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

struct Pipeline {
  CovarianceList vcm;
  Analysis analysis;
  Curvature ratios;
};

Pipeline run_vcm(const Points& points, double offset_radius, double convolution_radius) {
  Pipeline p;
  p.vcm = compute_vcm(points, offset_radius);
  p.analysis = analyze(points, convolve(points, p.vcm, convolution_radius));
  p.ratios = curvature(points, p.vcm, p.analysis, convolution_radius);
  return p;
}

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180.0 / kPi;
}

// A sphere of radius 2: κ₁ = κ₂ = 1/2 at every point, the normal radial. A quadric is the sphere
// to second order, so the fit is exact up to the r⁴ terms: (κr)² = 0.0225 here.
TEST(HeightFitCurvature, SphereCurvaturesAndNormals) {
  const double radius = 2.0, r = 0.3;
  const Points points = testing::sphere_points(20000, radius, 4);
  const Pipeline p = run_vcm(points, 0.1, r);
  const HeightFit fit = height_fit_curvature(points, p.analysis, r, p.ratios);
  double k1 = 0.0, k2 = 0.0, worst_normal = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    k1 += fit.curvature.k1[i] / points.rows();
    k2 += fit.curvature.k2[i] / points.rows();
    worst_normal = std::max(worst_normal, degrees_between(fit.normals.row(i).transpose(), points.row(i).transpose()));
    ASSERT_GE(fit.curvature.k1[i], fit.curvature.k2[i]);
    ASSERT_NEAR(fit.curvature.mean_abs_curvature[i], fit.curvature.k1[i] + fit.curvature.k2[i], 1e-12);
    // The normal keeps the side of the VCM's e1.
    ASSERT_GT(fit.normals.row(i).dot(p.analysis.normals.row(i)), 0.0);
  }
  EXPECT_NEAR(k1, 0.5, 0.005);
  EXPECT_NEAR(k2, 0.5, 0.005);
  EXPECT_LT(worst_normal, 0.05) << "the graph's normal at p is the sphere's to O(r³)";
  EXPECT_EQ(fit.fitted.sum(), points.rows());
}

// A cylinder of radius 1: k1 = 1 along the circle, k2 = 0 along the axis; away from the open ends.
// The circle's height h = x²/2 + x⁴/8 + … fitted by a quadric over the disc of radius r: the x⁴
// term's least-squares projection on (1, x², y²) (disc moments E x² = r²/4, E x⁴ = r⁴/8,
// E x²y² = r⁴/24, E x⁶ = 5r⁶/64, E x⁴y² = r⁶/64) adds 3r²/32 to the x² coefficient and nothing
// to y²'s: k1 = κ(1 + (3/16)(κr)²), k2 = 0.
TEST(HeightFitCurvature, CylinderCurvaturesAndDirections) {
  const double r = 0.25;
  const testing::SurfaceSample cylinder = testing::cylinder_sample(30000, 1.0, 1.5, 2);
  const Pipeline p = run_vcm(cylinder.positions, 0.1, r);
  const HeightFit fit = height_fit_curvature(cylinder.positions, p.analysis, r, p.ratios);
  double k1 = 0.0, k2 = 0.0, d1 = 0.0;
  int inner = 0;
  for (Eigen::Index i = 0; i < cylinder.positions.rows(); ++i) {
    if (std::abs(cylinder.positions(i, 2)) > 1.5 - 2 * r) continue;
    ++inner;
    k1 += fit.curvature.k1[i];
    k2 += fit.curvature.k2[i];
    d1 += degrees_between(fit.curvature.d1.row(i).transpose(), cylinder.d1.row(i).transpose());
  }
  EXPECT_NEAR(k1 / inner, 1.0 + 3.0 / 16.0 * r * r, 0.003);
  EXPECT_LT(k2 / inner, 0.01);
  EXPECT_LT(d1 / inner, 0.5);
}

// Near an open border B(p, r) ∩ S is one-sided: the VCM's averaged normal tilts by O(κr), the
// graph's does not. On the cylinder's rim the fit's normal error is a small part of e1's.
TEST(HeightFitCurvature, NormalsAtAnOpenBorder) {
  const double r = 0.25;
  const testing::SurfaceSample cylinder = testing::cylinder_sample(30000, 1.0, 1.5, 5);
  const Pipeline p = run_vcm(cylinder.positions, 0.1, r);
  const HeightFit fit = height_fit_curvature(cylinder.positions, p.analysis, r, p.ratios);
  double fitted = 0.0, averaged = 0.0;
  int rim = 0;
  for (Eigen::Index i = 0; i < cylinder.positions.rows(); ++i) {
    if (std::abs(cylinder.positions(i, 2)) < 1.5 - 0.5 * r) continue;
    ++rim;
    fitted += degrees_between(fit.normals.row(i).transpose(), cylinder.normals.row(i).transpose());
    averaged += degrees_between(p.analysis.normals.row(i).transpose(), cylinder.normals.row(i).transpose());
  }
  ASSERT_GT(rim, 100);
  EXPECT_LT(fitted / rim, 0.25 * averaged / rim) << "fit " << fitted / rim << " deg, e1 " << averaged / rim << " deg";
}

// 10% of the points of a plane lifted by 0.05 (a quarter of r): the reweighted fit ignores them.
TEST(HeightFitCurvature, ReweightingIgnoresOutliers) {
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> square(-1.0, 1.0), unit(0.0, 1.0);
  Points points(20000, 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) << square(generator), square(generator), unit(generator) < 0.1 ? 0.05 : 0.0;
  const double r = 0.2;
  const Pipeline p = run_vcm(points, 0.05, r);
  const HeightFit fit = height_fit_curvature(points, p.analysis, r, p.ratios);
  double worst = 0.0, k1 = 0.0;
  int inner = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (points(i, 2) != 0.0 || points.row(i).head<2>().cwiseAbs().maxCoeff() > 1.0 - r) continue;
    ++inner;
    worst = std::max(worst, degrees_between(fit.normals.row(i).transpose(), Eigen::Vector3d::UnitZ()));
    k1 += fit.curvature.k1[i];
  }
  EXPECT_LT(worst, 0.5);
  EXPECT_LT(k1 / inner, 0.01);
}

// Fewer than 6 samples in B(p, r): the fallback's values, and the VCM's normal.
TEST(HeightFitCurvature, FallsBackWhereUndetermined) {
  const Points points = testing::sphere_points(200, 1.0, 7);
  const double r = 0.05;  // ~0.1 neighbours per ball
  Pipeline p = run_vcm(points, 0.3, 0.3);
  p.ratios.k1.setConstant(7.0);
  const HeightFit fit = height_fit_curvature(points, p.analysis, r, p.ratios);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    EXPECT_EQ(fit.curvature.k1[i], 7.0);
    EXPECT_EQ(fit.normals.row(i), p.analysis.normals.row(i));
    EXPECT_EQ(fit.fitted[i], 0);
  }
}

TEST(HeightFitCurvature, SameForOneAndTwoThreads) {
  const Points points = testing::sphere_points(5000, 1.0, 9);
  const Pipeline p = run_vcm(points, 0.1, 0.2);
  const HeightFit one = height_fit_curvature(points, p.analysis, 0.2, p.ratios, {.threads = 1});
  const HeightFit two = height_fit_curvature(points, p.analysis, 0.2, p.ratios, {.threads = 2});
  EXPECT_EQ(one.curvature.k1, two.curvature.k1);
  EXPECT_EQ(one.curvature.k2, two.curvature.k2);
  EXPECT_EQ(one.normals, two.normals);
}

TEST(HeightFitCurvature, RejectsBadArguments) {
  const Points points = testing::sphere_points(500, 1.0, 1);
  const Pipeline p = run_vcm(points, 0.3, 0.3);
  EXPECT_THROW((void)height_fit_curvature(points, p.analysis, 0.0, p.ratios), std::invalid_argument);
  EXPECT_THROW((void)height_fit_curvature(points, p.analysis, 0.3, p.ratios, {.max_fit_points = 5}),
               std::invalid_argument);
  EXPECT_THROW((void)height_fit_curvature(points, p.analysis, 0.3, p.ratios, {.kernel = Kernel::Knn, .neighbor_count = 5}),
               std::invalid_argument);
  Curvature short_fallback = p.ratios;
  short_fallback.k1.resize(3);
  EXPECT_THROW((void)height_fit_curvature(points, p.analysis, 0.3, short_fallback), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
