// tests/planar/planar_estimate_test.cpp — normals, curvature and corners of sampled planar curves
// against closed forms: the circle, the ellipse κ(t) = ab/(a² sin²t + b² cos²t)^{3/2}, the square's
// corners and Lemma 7.2's wedge.
#include "vcm/planar/planar_estimate.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_degrees(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), std::abs(a.dot(b))) * 180.0 / kPi;
}

TEST(PlanarEstimate, CurvatureInversionIsExactOnTheCircleRatio) {
  // On a circle of radius ρ, B(p,r) holds the arc of half-angle a = 2 asin(r/2ρ), and
  // l2/l1 = (2a − sin 2a)/(2a + sin 2a); the inversion returns 1/ρ.
  for (const double ratio_r_rho : {1e-3, 0.05, 0.3, 1.0, 1.4}) {
    SCOPED_TRACE(ratio_r_rho);
    const double a = 2.0 * std::asin(ratio_r_rho / 2.0);
    const double m = (2 * a - std::sin(2 * a)) / (2 * a + std::sin(2 * a));
    EXPECT_NEAR(planar_curvature_from_ratio(m, ratio_r_rho) * 1.0, 1.0, 1e-9);
  }
  // Leading order, the 2D eq. 6.10: l2/l1 ≈ κ²r²/3.
  EXPECT_NEAR(planar_curvature_from_ratio(1e-8, 0.5), std::sqrt(3e-8) / 0.5, 1e-9);
  EXPECT_EQ(planar_curvature_from_ratio(0.0, 0.5), 0.0);
  // A half circle in the ball (r = √2 ρ) gives l1 = l2: the largest curvature the ratio can tell.
  EXPECT_NEAR(planar_curvature_from_ratio(1.0, 0.5), std::numbers::sqrt2 / 0.5, 1e-12);
}

TEST(PlanarEstimate, CornerThresholdIsLemma72Wedge) {
  // The wedge of angle α (Lemma 7.2) has l2/(l1+l2) = (α − sin α)/(2α): check the threshold against
  // the exact planar VCM of a corner sample whose cell, inside B(p,R), is that wedge (two rays of
  // samples from the vertex, spacing 2e-4 R, so the strips of the other samples are negligible).
  for (const double degrees : {45.0, 90.0, 135.0}) {
    SCOPED_TRACE(degrees);
    const double alpha = degrees * kPi / 180.0, radius = 1.0, spacing = 2e-4;
    // Rays along the directions perpendicular to the two one-sided normals at ±α/2 from e = (1,0).
    const Eigen::Vector2d first(std::cos(alpha / 2 + kPi / 2), std::sin(alpha / 2 + kPi / 2));
    const Eigen::Vector2d second(std::cos(-alpha / 2 - kPi / 2), std::sin(-alpha / 2 - kPi / 2));
    Points2 points(1 + 2 * 10000, 2);
    points.row(0).setZero();
    for (Eigen::Index k = 1; k <= 10000; ++k) {
      points.row(k) = (k * spacing * first).transpose();
      points.row(10000 + k) = (k * spacing * second).transpose();
    }
    const Eigen::Matrix2d vertex = planar_vcm(points, radius)[0];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(vertex);
    const double l1 = solver.eigenvalues()[1], l2 = solver.eigenvalues()[0];
    EXPECT_NEAR(l1, std::pow(radius, 4) / 8 * (alpha + std::sin(alpha)), 1e-3 * l1);
    EXPECT_NEAR(l2 / (l1 + l2), planar_corner_threshold(alpha), 2e-3);
  }
  for (const double degrees : {30.0, 90.0, 150.0}) {
    const double alpha = degrees * kPi / 180.0;
    EXPECT_NEAR(planar_corner_threshold(alpha), 0.5 * (alpha - std::sin(alpha)) / alpha, 1e-15);
    EXPECT_NEAR(planar_corner_score(alpha, 0.0), planar_corner_threshold(alpha), 1e-15);
  }
}

TEST(PlanarEstimate, CircleCurvatureWithinTwoPercentAndNormalsWithinTwoTenthsOfADegree) {
  // Acceptance: a circle of radius ρ, 10k points uniformly at random.
  const double rho = 2.0, offset_radius = 0.5 * rho, convolution_radius = 0.2 * rho;
  std::mt19937 random(2024);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  Points2 points(10000, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double t = angle(random);
    points.row(i) << rho * std::cos(t) + 0.3, rho * std::sin(t) - 0.1;
  }
  const PlanarEstimate estimate = planar_estimate(points, planar_vcm(points, offset_radius), convolution_radius);
  double worst_curvature = 0.0, worst_angle = 0.0, mean_curvature = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector2d radial = (points.row(i) - Eigen::RowVector2d(0.3, -0.1)).transpose().normalized();
    worst_curvature = std::max(worst_curvature, std::abs(estimate.curvatures[i] * rho - 1.0));
    mean_curvature += estimate.curvatures[i] * rho / static_cast<double>(points.rows());
    worst_angle = std::max(worst_angle, angle_degrees(estimate.normals.row(i).transpose(), radial));
    EXPECT_GT(estimate.normals.row(i).dot(radial.transpose()), 0.0);  // oriented outwards
  }
  std::printf("[ figures  ] circle rho=%g, 10k points: mean k*rho = %.5f, max |k*rho - 1| = %.4f, max normal error = %.4f deg\n",
              rho, mean_curvature, worst_curvature, worst_angle);
  EXPECT_LT(worst_curvature, 0.02);
  EXPECT_LT(worst_angle, 0.2);
  EXPECT_EQ(estimate.corners.sum(), 0);
}

TEST(PlanarEstimate, EllipseCurvatureMatchesClosedFormWithinThreePercentRms) {
  // x = a cos t, y = b sin t, uniformly in arc length (rejection on the speed);
  // κ(t) = ab/(a² sin²t + b² cos²t)^{3/2}, from b/a² = 0.5 to a/b² = 4. Reach b²/a = 0.25 > R.
  const double a = 1.0, b = 0.5, offset_radius = 0.1, convolution_radius = 0.05;
  std::mt19937 random(99);
  std::uniform_real_distribution<double> parameter(0.0, 2.0 * kPi), unit(0.0, 1.0);
  Points2 points(10000, 2);
  Eigen::VectorXd exact(points.rows());
  for (Eigen::Index i = 0; i < points.rows();) {
    const double t = parameter(random);
    const double speed = std::sqrt(a * a * std::sin(t) * std::sin(t) + b * b * std::cos(t) * std::cos(t));
    if (unit(random) * a > speed) continue;
    points.row(i) << a * std::cos(t), b * std::sin(t);
    exact[i] = a * b / std::pow(speed, 3);
    ++i;
  }
  const PlanarEstimate estimate = planar_estimate(points, planar_vcm(points, offset_radius), convolution_radius);
  const double rms = std::sqrt(((estimate.curvatures - exact).array() / exact.array()).square().mean());
  std::printf("[ figures  ] ellipse a=1 b=0.5, 10k points, R=%g r=%g: RMS relative curvature error %.4f\n",
              offset_radius, convolution_radius, rms);
  EXPECT_LT(rms, 0.03);
  EXPECT_EQ(estimate.corners.sum(), 0);
}

TEST(PlanarEstimate, SquareFlagsItsFourCornersAndNothingElse) {
  // Unit square, 4000 points uniformly along the perimeter; corners have external angle 90°.
  const double offset_radius = 0.25, convolution_radius = 0.05;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> along(0.0, 4.0);
  Points2 points(4004, 2);
  for (Eigen::Index i = 0; i < 4000; ++i) {
    const double s = along(random);
    const int side = std::min(3, static_cast<int>(s));
    const double u = s - side;
    const Eigen::RowVector2d positions[4] = {{u, 0.0}, {1.0, u}, {1.0 - u, 1.0}, {0.0, 1.0 - u}};
    points.row(i) = positions[side];
  }
  const Eigen::Matrix<double, 4, 2, Eigen::RowMajor> vertices = (Eigen::Matrix<double, 4, 2, Eigen::RowMajor>() << 0, 0, 1, 0, 1, 1, 0, 1).finished();
  points.bottomRows(4) = vertices;  // the corners themselves are samples
  const PlanarEstimate estimate = planar_estimate(points, planar_vcm(points, offset_radius), convolution_radius);
  int flagged_per_corner[4] = {0, 0, 0, 0};
  double farthest_flagged = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    int nearest = 0;
    double distance = 1e9;
    for (int c = 0; c < 4; ++c) {
      const double d = (points.row(i) - vertices.row(c)).norm();
      if (d < distance) distance = d, nearest = c;
    }
    if (estimate.corners[i]) {
      ++flagged_per_corner[nearest];
      farthest_flagged = std::max(farthest_flagged, distance);
    } else {
      EXPECT_GT(distance, 0.5 * convolution_radius) << "a point within r/2 of a corner is not flagged";
    }
  }
  for (int c = 0; c < 4; ++c) EXPECT_GT(flagged_per_corner[c], 0) << "corner " << c;
  EXPECT_LT(farthest_flagged, convolution_radius * 1.05);  // nothing else: only within r of a corner
  // At the vertex the score follows the first-order model with ρ = r/R (docs/method.md).
  for (Eigen::Index i = 4000; i < 4004; ++i)
    EXPECT_NEAR(estimate.edge_scores[i], planar_corner_score(kPi / 2, convolution_radius / offset_radius), 0.01);
  std::printf("[ figures  ] square: flagged %d %d %d %d points at the corners, farthest %.4f (r = %g); vertex score %.4f, model %.4f\n",
              flagged_per_corner[0], flagged_per_corner[1], flagged_per_corner[2], flagged_per_corner[3],
              farthest_flagged, convolution_radius, estimate.edge_scores[4000],
              planar_corner_score(kPi / 2, convolution_radius / offset_radius));
}

TEST(PlanarEstimate, SameForAnyThreadCount) {
  std::mt19937 random(8);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  Points2 points(3000, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double t = angle(random);
    points.row(i) << 1.5 * std::cos(t), std::sin(t);
  }
  const CovarianceList2 vcm = planar_vcm(points, 0.3);
  const PlanarEstimate one = planar_estimate(points, vcm, 0.1, {.threads = 1});
  const PlanarEstimate two = planar_estimate(points, vcm, 0.1, {.threads = 2});
  EXPECT_EQ(one.curvatures, two.curvatures);
  EXPECT_EQ(one.normals, two.normals);
  EXPECT_EQ(one.edge_scores, two.edge_scores);
}

}  // namespace
}  // namespace vcm
