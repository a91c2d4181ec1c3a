// tests/estimate/analyze_test.cpp — eigen-analysis, sphere normals, and Proposition 7.1.
#include "vcm/estimate/analyze.h"

#include "support/shapes.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace vcm {
namespace {

TEST(Analyze, SortsEigenpairsAndScoresEdges) {
  Points points(2, 3);
  points << 1, 0, 0, -1, 0, 0;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Covariance m = rotation * Eigen::Vector3d(2.0, 5.0, 1.0).asDiagonal() * rotation.transpose();
  const Analysis a = analyze(points, {m, m});
  EXPECT_NEAR(a.eigenvalues(0, 0), 5.0, 1e-12);
  EXPECT_NEAR(a.eigenvalues(0, 1), 2.0, 1e-12);
  EXPECT_NEAR(a.eigenvalues(0, 2), 1.0, 1e-12);
  EXPECT_NEAR(a.edge_scores[0], 2.0 / 8.0, 1e-14);
  const Eigen::Vector3d expected_normal = rotation.col(1);
  EXPECT_NEAR(std::abs(a.normals.row(0).dot(expected_normal.transpose())), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(a.edge_directions.row(0).dot(rotation.col(2).transpose())), 1.0, 1e-12);
  // Oriented away from the centroid (0): the two points get opposite normals.
  EXPECT_GT(a.normals.row(0).dot(points.row(0)), 0.0);
  EXPECT_GT(a.normals.row(1).dot(points.row(1)), 0.0);
}

TEST(Analyze, ZeroMatrixGivesZeroScore) {
  Points points(1, 3);
  points << 0, 0, 0;
  const Analysis a = analyze(points, {Covariance::Zero()});
  EXPECT_EQ(a.edge_scores[0], 0.0);
}

double angle_degrees(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

// Issue acceptance: the unit sphere with 20k points, mean normal error < 0.5°.
TEST(Analyze, SphereNormalsWithinHalfDegree) {
  const Points points = testing::sphere_points(20000, 1.0, 2024);
  const double r = 0.1, R = 0.5;  // B(p, 0.1) holds ≈ 50 points
  const Analysis a = analyze(points, convolve(points, compute_vcm(points, R), r));
  double total = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) total += angle_degrees(a.normals.row(i), points.row(i));
  const double mean = total / points.rows();
  RecordProperty("mean_normal_error_degrees", std::to_string(mean));
  EXPECT_LT(mean, 0.5);
  // Oriented outwards on this star-shaped cloud.
  for (Eigen::Index i = 0; i < points.rows(); ++i) ASSERT_GT(a.normals.row(i).dot(points.row(i)), 0.0) << i;
}

// A roof: two half-planes meeting along the y axis with external angle α (normals
// u± = (±sin α/2, 0, cos α/2)), grid-sampled with spacing δ on |y| ≤ 2r, 0 ≤ t ≤ 2r.
Points roof(double alpha, double r, double spacing) {
  const int along = static_cast<int>(std::round(2 * r / spacing));
  std::vector<Eigen::RowVector3d> rows;
  const Eigen::RowVector3d plus(std::cos(alpha / 2), 0, -std::sin(alpha / 2));
  const Eigen::RowVector3d minus(-std::cos(alpha / 2), 0, -std::sin(alpha / 2));
  for (int j = -along; j <= along; ++j) {
    const Eigen::RowVector3d y(0, j * spacing, 0);
    rows.push_back(y);  // the crease
    for (int i = 1; i <= along; ++i) {
      rows.push_back(y + i * spacing * plus);
      rows.push_back(y + i * spacing * minus);
    }
  }
  Points points(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) points.row(static_cast<Eigen::Index>(k)) = rows[k];
  return points;
}

// Proposition 7.1 and Lemma 7.2: on a crease, l2/l1 → (α − sin α)/(α + sin α) as r/R → 0.
// To first order in ρ = r/R the faces add (π/3) R³ r² (cos² α/2, sin² α/2) to (λ1, λ2) beside the
// edge's R⁴ r (α ± sin α)/4 (derivation in docs/method.md), so
//   l2/l1 ≈ [α − sin α + (4π/3) ρ sin²(α/2)] / [α + sin α + (4π/3) ρ cos²(α/2)].
// We check the trend towards the limit, the limit within 6% at ρ = 0.01, and the first-order
// prediction within 2% at every ρ.
TEST(Analyze, CreaseEigenvalueRatioFollowsProposition71) {
  for (const double degrees : {60.0, 90.0}) {
    SCOPED_TRACE(degrees);
    const double alpha = degrees * M_PI / 180.0, R = 1.0;
    const double limit = (alpha - std::sin(alpha)) / (alpha + std::sin(alpha));
    double previous_error = 1e9;
    for (const double r : {0.04, 0.02, 0.01}) {
      SCOPED_TRACE(r);
      const Points points = roof(alpha, r, r / 20);
      const CovarianceList vcm = compute_vcm(points, R);
      Covariance sum = Covariance::Zero();
      for (Eigen::Index i = 0; i < points.rows(); ++i)
        if (points.row(i).norm() <= r) sum += vcm[i];
      const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Covariance>(sum).eigenvalues();
      const double ratio = l[1] / l[2];
      const double rho = r / R;
      const double first_order = (alpha - std::sin(alpha) + 4 * M_PI / 3 * rho * std::pow(std::sin(alpha / 2), 2)) /
                                 (alpha + std::sin(alpha) + 4 * M_PI / 3 * rho * std::pow(std::cos(alpha / 2), 2));
      const double error = std::abs(ratio / limit - 1.0);
      EXPECT_LT(std::abs(ratio / first_order - 1.0), 0.02) << "ratio " << ratio << " predicted " << first_order;
      EXPECT_LT(error, previous_error) << "the ratio must approach the limit as r/R shrinks";
      previous_error = error;
      if (r == 0.01) EXPECT_LT(error, 0.06) << "ratio " << ratio << " limit " << limit;
    }
  }
}

}  // namespace
}  // namespace vcm
