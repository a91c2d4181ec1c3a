// tests/estimate/curvature_test.cpp — principal curvatures (§6, eq. 6.10) against closed forms:
// the exact cap integrals of the sphere and the cylinder, and sampled spheres, cylinders and tori.
#include "vcm/estimate/curvature.h"
#include "estimate/second_order_inversion.h"

#include "support/analytic_surfaces.h"
#include "support/shapes.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_degrees(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / kPi;
}

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

// Exact tangential/normal ratio of ∫_{B(p,r)∩S} χ n nᵀ dA on the sphere of radius ρ, t = r²/ρ²:
// with the chord d, cos θ = 1 − d²/2ρ² and dA = 2π d dd, so both moments are polynomials in d.
double sphere_ratio(double t, Kernel kernel) {
  if (kernel == Kernel::Hat) return t * (42.0 - 5.0 * t) / (2.0 * (140.0 - 42.0 * t + 5.0 * t * t));
  return t * (6.0 - t) / (2.0 * (12.0 - 6.0 * t + t * t));
}

// The same ratio on the cylinder of radius ρ (axis y, p at φ = 0): the points of B(p,r) at angle φ
// span |y| ≤ h(φ) = √(r² − 2ρ²(1 − cos φ)) and carry n = (sin φ, 0, cos φ). φ = φ0 sin θ removes
// the square-root end points; the y-integral of the hat weight 1 − √(c² + y²)/r is closed-form.
double cylinder_ratio(double rho, double r, Kernel kernel) {
  const double phi0 = 2.0 * std::asin(r / (2.0 * rho));
  double across = 0.0, along_normal = 0.0;
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    const double theta = -kPi / 2 + (k + 0.5) * kPi / steps;
    const double phi = phi0 * std::sin(theta), jacobian = phi0 * std::cos(theta) * kPi / steps;
    const double c2 = 2.0 * rho * rho * (1.0 - std::cos(phi));
    const double h = std::sqrt(std::max(0.0, r * r - c2));
    double weight = 2.0 * h;  // ∫_{−h}^{h} 1 dy
    if (kernel == Kernel::Hat) {
      // ∫_{−h}^{h} (1 − √(c² + y²)/r) dy = 2h − [h r + c² asinh(h/c)]/r   (c² + h² = r²)
      const double c = std::sqrt(c2);
      weight = 2.0 * h - (h * r + (c > 0.0 ? c2 * std::asinh(h / c) : 0.0)) / r;
    }
    across += weight * std::sin(phi) * std::sin(phi) * jacobian;
    along_normal += weight * std::cos(phi) * std::cos(phi) * jacobian;
  }
  return across / along_normal;
}

// The second-order inversion recovers κ²r² from the exact ratios to O(κ⁶r⁶): the leading term of
// eq. 6.10 alone is off by 4κ²r²/12 (sphere) and 5κ²r²/32 (cylinder) relative.
TEST(Curvature, SecondOrderInversionOfExactCapIntegrals) {
  for (const Kernel kernel : {Kernel::Ball, Kernel::Hat}) {
    SCOPED_TRACE(kernel == Kernel::Ball ? "ball" : "hat");
    const double c = kernel == Kernel::Hat ? 3.0 / 20.0 : 0.25;
    for (const double r : {0.1, 0.2, 0.3, 0.4}) {
      SCOPED_TRACE(r);
      const double rho = 1.0, u = c * r * r / (rho * rho);
      const double sphere = sphere_ratio(r * r / (rho * rho), kernel);
      const Eigen::Vector2d us = detail::invert_second_order({sphere, sphere}, kernel);
      EXPECT_LT(std::abs(us[0] / u - 1.0), 0.1 * std::pow(r / rho, 4)) << "sphere " << sphere;
      EXPECT_NEAR(us[0], us[1], 1e-15);
      EXPECT_GT(std::abs(sphere / u - 1.0), 0.09 * r * r) << "the leading term alone must be visibly off";
      const double cylinder = cylinder_ratio(rho, r, kernel);
      const Eigen::Vector2d uc = detail::invert_second_order({cylinder, 0.0}, kernel);
      EXPECT_LT(std::abs(uc[0] / u - 1.0), 0.1 * std::pow(r / rho, 4)) << "cylinder " << cylinder;
      EXPECT_EQ(uc[1], 0.0);
    }
  }
}

struct CurvatureRun {
  Curvature corrected, paper;  // all corrections; the leading term of eq. 6.10 alone
};

CurvatureRun run(const Points& points, const CovarianceList& vcm, double r, Kernel kernel, int neighbor_count = 50) {
  const Analysis analysis = analyze(points, convolve(points, vcm, r, {.kernel = kernel, .neighbor_count = neighbor_count}));
  const CurvatureOptions options{.kernel = kernel, .neighbor_count = neighbor_count};
  CurvatureOptions paper = options;
  paper.remove_cell_thickness = false, paper.second_order = false;
  return {curvature(points, vcm, analysis, r, options), curvature(points, vcm, analysis, r, paper)};
}

const char* name(Kernel kernel) { return kernel == Kernel::Ball ? "ball" : kernel == Kernel::Hat ? "hat" : "knn"; }

// Issue acceptance: a densely sampled sphere of radius ρ gives k1 ≈ k2 ≈ 1/ρ within 3%.
TEST(Curvature, SphereWithinThreePercent) {
  const double rho = 2.0, r = 0.3 * rho;
  for (const Kernel kernel : {Kernel::Ball, Kernel::Hat, Kernel::Knn}) {
    SCOPED_TRACE(name(kernel));
    // knn sums k matrices per point (k² work in the neighbour search): a sparser cloud for it.
    const int count = kernel == Kernel::Knn ? 10000 : 40000;
    const Points points = testing::sphere_points(count, rho, 77);
    // knn: k = the expected number of samples in B(p, r), whose cap has area πr², so r_k ≈ r.
    const int k = static_cast<int>(std::lround(count * kPi * r * r / (4 * kPi * rho * rho)));
    const CurvatureRun c = run(points, compute_vcm(points, 0.5 * rho), r, kernel, k);
    std::vector<double> error;
    double mean1 = 0.0, mean2 = 0.0, paper = 0.0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      mean1 += c.corrected.k1[i] * rho / points.rows();
      mean2 += c.corrected.k2[i] * rho / points.rows();
      paper += 0.5 * (c.paper.k1[i] + c.paper.k2[i]) * rho / points.rows();
      error.push_back(std::max(std::abs(c.corrected.k1[i] * rho - 1.0), std::abs(c.corrected.k2[i] * rho - 1.0)));
      ASSERT_GE(c.corrected.k1[i], c.corrected.k2[i]);
      ASSERT_GE(c.corrected.k2[i], 0.0);
      ASSERT_EQ(c.corrected.mean_abs_curvature[i], c.corrected.k1[i] + c.corrected.k2[i]);
    }
    RecordProperty(std::string(name(kernel)) + "_mean_k1_rho", std::to_string(mean1));
    RecordProperty(std::string(name(kernel)) + "_mean_k2_rho", std::to_string(mean2));
    RecordProperty(std::string(name(kernel)) + "_uncorrected_mean_k_rho", std::to_string(paper));
    EXPECT_NEAR(mean1, 1.0, 0.03);
    EXPECT_NEAR(mean2, 1.0, 0.03);
    // Point by point only on the dense clouds: at 10k points (knn) single estimates scatter more.
    if (kernel != Kernel::Knn) EXPECT_LT(quantile(error, 0.95), 0.03) << "95% of the points have both curvatures within 3%";
    EXPECT_GT(paper - 1.0, 0.03) << "without the corrections eq. 6.10 overestimates (cell thickness, cap)";
  }
}

// Issue acceptance: a cylinder gives k1 ≈ 1/ρ, k2 ≈ 0 and d1 along the circle (away from its two
// open ends, where the offset cells are not those of a closed surface).
TEST(Curvature, CylinderOneCurvatureAlongTheCircle) {
  const double rho = 1.0, half_length = 1.0, r = 0.3 * rho;
  const testing::SurfaceSample s = testing::cylinder_sample(30000, rho, half_length, 5);
  const CurvatureRun c = run(s.positions, compute_vcm(s.positions, 0.5 * rho), r, Kernel::Ball);
  double mean1 = 0.0, mean2 = 0.0, direction = 0.0, paper2 = 0.0;
  int count = 0;
  std::vector<double> error1, angle;
  for (Eigen::Index i = 0; i < s.positions.rows(); ++i) {
    if (std::abs(s.positions(i, 2)) > half_length - 2.0 * r) continue;
    mean1 += c.corrected.k1[i] * rho, mean2 += c.corrected.k2[i] * rho, paper2 += c.paper.k2[i] * rho;
    direction += angle_degrees(c.corrected.d1.row(i), s.d1.row(i));
    error1.push_back(std::abs(c.corrected.k1[i] * rho - 1.0));
    angle.push_back(angle_degrees(c.corrected.d1.row(i), s.d1.row(i)));
    ++count;
  }
  mean1 /= count, mean2 /= count, direction /= count, paper2 /= count;
  RecordProperty("mean_k1_rho", std::to_string(mean1));
  RecordProperty("mean_k2_rho", std::to_string(mean2));
  RecordProperty("mean_d1_error_degrees", std::to_string(direction));
  RecordProperty("uncorrected_mean_k2_rho", std::to_string(paper2));
  EXPECT_NEAR(mean1, 1.0, 0.03);
  EXPECT_LT(mean2, 0.03);
  EXPECT_LT(quantile(error1, 0.95), 0.03);
  EXPECT_LT(direction, 1.0);
  EXPECT_LT(quantile(angle, 0.99), 2.0);
  EXPECT_GT(paper2, 0.1) << "without the cell-thickness term k2 is far from 0";
}

// Issue acceptance: on the torus both principal curvatures — 1/b along the meridian and
// cos v/(a + b cos v) along the parallel — and both directions.
TEST(Curvature, TorusBothCurvaturesAndDirections) {
  const double a = 1.0, b = 0.4;
  const testing::SurfaceSample s = testing::torus_sample(40000, a, b, 5);
  const CovarianceList vcm = compute_vcm(s.positions, 0.75 * b);  // R below the reach b
  for (const Kernel kernel : {Kernel::Ball, Kernel::Hat}) {
    SCOPED_TRACE(name(kernel));
    const double r = kernel == Kernel::Ball ? 0.12 : 0.15;  // B(p,r) ∩ S ≈ 115 and 180 points
    const CurvatureRun c = run(s.positions, vcm, r, kernel);
    double error1 = 0.0, error2 = 0.0, bias2 = 0.0, direction1 = 0.0, direction2 = 0.0;
    const auto n = static_cast<double>(s.positions.rows());
    for (Eigen::Index i = 0; i < s.positions.rows(); ++i) {
      error1 += std::abs(c.corrected.k1[i] - s.k1[i]) / n;
      error2 += std::abs(c.corrected.k2[i] - s.k2[i]) / n;
      bias2 += (c.corrected.k2[i] - s.k2[i]) / n;
      direction1 += angle_degrees(c.corrected.d1.row(i), s.d1.row(i)) / n;
      direction2 += angle_degrees(c.corrected.d2.row(i), s.d2.row(i)) / n;
    }
    // Both errors are measured against the larger curvature 1/b; k2 spans [0, 1/(a − b)].
    RecordProperty(std::string(name(kernel)) + "_mean_abs_error_k1_b", std::to_string(error1 * b));
    RecordProperty(std::string(name(kernel)) + "_mean_abs_error_k2_b", std::to_string(error2 * b));
    RecordProperty(std::string(name(kernel)) + "_mean_d1_d2_error_degrees", std::to_string(direction1) + " " + std::to_string(direction2));
    EXPECT_LT(error1 * b, 0.03);
    EXPECT_LT(error2 * b, 0.03);
    EXPECT_LT(std::abs(bias2) * b, 0.01);
    EXPECT_LT(direction1, 2.0);
    EXPECT_LT(direction2, 2.0);
    // Inner and outer equators (v = π, 0): κ₂ = 1/(a − b) and 1/(a + b), each within 5%.
    for (const double sign : {-1.0, 1.0}) {
      SCOPED_TRACE(sign);
      double sum = 0.0;
      int count = 0;
      for (Eigen::Index i = 0; i < s.positions.rows(); ++i) {
        const double radial = std::hypot(s.positions(i, 0), s.positions(i, 1));
        if (std::abs(s.positions(i, 2)) < 0.1 * b && sign * (radial - a) > 0.0) sum += c.corrected.k2[i], ++count;
      }
      const double expected = 1.0 / (a + sign * b);
      EXPECT_NEAR(sum / count, expected, 0.05 * expected);
    }
  }
}

TEST(Curvature, ZeroMatrixGivesZeroCurvature) {
  Points points(4, 3);
  points << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Analysis analysis;
  analysis.eigenvalues = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(4, 3);
  analysis.normals = Points::Zero(4, 3);
  analysis.normals.col(2).setOnes();
  analysis.middle_directions = Points::Zero(4, 3);
  analysis.middle_directions.col(0).setOnes();
  analysis.edge_directions = Points::Zero(4, 3);
  analysis.edge_directions.col(1).setOnes();
  analysis.edge_scores = Eigen::VectorXd::Zero(4);
  const Curvature c = curvature(points, CovarianceList(4, Covariance::Zero()), analysis, 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.k1[i], 0.0);
    EXPECT_EQ(c.k2[i], 0.0);
    EXPECT_NEAR(c.d1.row(i).norm(), 1.0, 1e-12);
    EXPECT_NEAR(c.d1.row(i).dot(c.d2.row(i)), 0.0, 1e-12);
  }
}

TEST(Curvature, RejectsBadArguments) {
  const Points points = testing::sphere_points(100, 1.0, 1);
  const CovarianceList vcm = compute_vcm(points, 0.5);
  const Analysis analysis = analyze(points, convolve(points, vcm, 0.3));
  EXPECT_THROW((void)curvature(points, CovarianceList(99), analysis, 0.3), std::invalid_argument);
  EXPECT_THROW((void)curvature(points, vcm, analysis, 0.0), std::invalid_argument);
  EXPECT_THROW((void)curvature(points, vcm, analysis, 0.3, {.kernel = Kernel::Knn, .neighbor_count = 0}), std::invalid_argument);
  EXPECT_THROW((void)curvature(points.topRows(50), vcm, analysis, 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
