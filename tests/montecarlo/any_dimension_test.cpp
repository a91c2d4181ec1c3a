// tests/montecarlo/any_dimension_test.cpp — the d-dimensional stages (kd-tree, convolution,
// eigen-analysis) against brute force and closed forms, and the whole Monte-Carlo path in d = 4
// and 5: normals of the unit hypersphere, and a "hyper-crease" (two half-hyperplanes meeting at a
// right angle along a codimension-2 face) detected by the number of large eigenvalues (§7).
#include "monte_carlo_test_support.h"
#include "vcm/montecarlo/analyze_nd.h"
#include "vcm/montecarlo/convolve_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"
#include "vcm/montecarlo/monte_carlo_vcm.h"
#include "vcm/montecarlo/ray_vcm.h"

#include <Eigen/Householder>
#include <Eigen/LU>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace vcm {
namespace {

double angle_degrees(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / std::numbers::pi;
}

TEST(MonteCarloKdTreeNd, MatchesBruteForce) {
  std::mt19937 random(1);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (int d : {2, 4, 7}) {
    SCOPED_TRACE(d);
    PointsNd points(500, d);
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      for (int k = 0; k < d; ++k) points(i, k) = coordinate(random);
    const KdTreeNd tree(points);
    std::vector<Neighbor> found;
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd query(d);
      for (int k = 0; k < d; ++k) query[k] = coordinate(random);
      const Eigen::VectorXd squared = (points.rowwise() - query.transpose()).rowwise().squaredNorm();
      Eigen::Index best = 0;
      squared.minCoeff(&best);
      EXPECT_EQ(tree.nearest(query.data()).index, best);
      const double radius = 0.6;
      const auto inside = static_cast<std::size_t>((squared.array() < radius * radius).count());
      EXPECT_EQ(tree.count_within_radius(query.data(), radius), inside);
      tree.within_radius(query.data(), radius, found);
      EXPECT_EQ(found.size(), inside);
      tree.nearest(query.data(), 10, found);
      std::vector<double> sorted(squared.data(), squared.data() + squared.size());
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(found.size(), 10u);
      EXPECT_DOUBLE_EQ(found[9].squared_distance, sorted[9]);
    }
  }
}

TEST(MonteCarloConvolveNd, MatchesBruteForceSums) {
  std::mt19937 random(2);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  const int d = 4;
  PointsNd points(300, d);
  CovarianceListNd vcm(300);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    for (int k = 0; k < d; ++k) points(i, k) = coordinate(random);
    const Eigen::MatrixXd a = Eigen::MatrixXd::Random(d, d);
    vcm[static_cast<std::size_t>(i)] = a * a.transpose();
  }
  const double r = 0.35;
  const CovarianceListNd ball = convolve_nd(points, vcm, r);
  const CovarianceListNd hat = convolve_nd(points, vcm, r, {.kernel = Kernel::Hat});
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::MatrixXd ball_sum = Eigen::MatrixXd::Zero(d, d), hat_sum = Eigen::MatrixXd::Zero(d, d);
    for (Eigen::Index j = 0; j < points.rows(); ++j) {
      const double distance = (points.row(i) - points.row(j)).norm();
      if (distance < r) {
        ball_sum += vcm[static_cast<std::size_t>(j)];
        hat_sum += (1.0 - distance / r) * vcm[static_cast<std::size_t>(j)];
      }
    }
    EXPECT_LT((ball[static_cast<std::size_t>(i)] - ball_sum).norm(), 1e-12 * ball_sum.norm());
    EXPECT_LT((hat[static_cast<std::size_t>(i)] - hat_sum).norm(), 1e-12 * hat_sum.norm());
  }
}

TEST(MonteCarloAnalyzeNd, EigenpairsOfKnownMatrices) {
  // V = Q diag(4, 2, 0.01, 0.001) Qᵀ: eigenvalues sorted, e1 = Q's first column (sign outward),
  // edge score 2/6.011, two eigenvalues above the threshold.
  const int d = 4;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Random(d, d).householderQr().householderQ();
  const Eigen::VectorXd values = (Eigen::VectorXd(d) << 4.0, 2.0, 0.01, 0.001).finished();
  PointsNd points(2, d);
  points.row(0) = q.col(0).transpose();
  points.row(1) = -q.col(0).transpose();
  const CovarianceListNd convolved(2, q * values.asDiagonal() * q.transpose());
  const AnalysisNd analysis = analyze_nd(points, convolved);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT((analysis.eigenvalues.row(i).transpose() - values).norm(), 1e-12);
    EXPECT_NEAR(analysis.edge_scores[i], 2.0 / values.sum(), 1e-14);
    EXPECT_EQ(analysis.normal_cone_dimensions[i], 2);
    EXPECT_GT(analysis.normals.row(i).dot(points.row(i)), 1.0 - 1e-12);  // oriented away from the centroid 0
  }
}

// Unit hypersphere S^{d−1}: the normal at p is p. n samples, R = 0.5 (reach 1), hat kernel. The
// tilt of e1 comes from the sampling (the union of the cells in B(p,r) is a cap with a ragged
// rim), so r is large: the cap is symmetric about p whatever its size, and the sphere's curvature
// does not tilt e1.
void check_hypersphere_normals(int d, int count, double convolution_radius, int direction_count) {
  const PointsNd points = testing::hypersphere_points(count, d, 1.0, 100 + d);
  const ConvolveNdOptions hat{.kernel = Kernel::Hat};
  const auto worst_angle = [&](const CovarianceListNd& vcm) {
    const AnalysisNd analysis = analyze_nd(points, convolve_nd(points, vcm, convolution_radius, hat));
    double worst = 0.0, mean = 0.0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const double angle = angle_degrees(analysis.normals.row(i).transpose(), points.row(i).transpose());
      worst = std::max(worst, angle);
      mean += angle / static_cast<double>(points.rows());
    }
    return std::pair{worst, mean};
  };
  const auto [ray_worst, ray_mean] = worst_angle(ray_vcm(points, 0.5, {.direction_count = direction_count}));
  std::printf("[ figures  ] S^%d in R^%d, %d points, R=0.5, r=%g: normal error, rays (M=%d): max %.3f mean %.3f deg\n",
              d - 1, d, count, convolution_radius, direction_count, ray_worst, ray_mean);
  EXPECT_LT(ray_worst, 1.0);
}

TEST(MonteCarloAnyDimension, HypersphereNormalsWithinOneDegreeInFourDimensions) {
  check_hypersphere_normals(4, 4000, 1.0, 128);
}

TEST(MonteCarloAnyDimension, HypersphereNormalsWithinOneDegreeInFiveDimensions) {
  check_hypersphere_normals(5, 5000, 1.1, 128);
}

TEST(MonteCarloAnyDimension, PaperEstimatorConvergesToTheRayEstimateInFourDimensions) {
  // No exact VCM in R^4: the reference is the ray estimator with many rays (both are unbiased for
  // V(p)); Fig. 3's error must fall like 1/√N between N and 16N.
  const PointsNd points = testing::hypersphere_points(300, 4, 1.0, 44);
  const double radius = 0.5;
  const CovarianceListNd reference = ray_vcm(points, radius, {.direction_count = 1024});
  const auto error_at = [&](std::int64_t steps_per_point, std::uint64_t seed) {
    return testing::relative_error(monte_carlo_vcm(points, radius, {.sample_count = steps_per_point * 300, .seed = seed}).vcm, reference);
  };
  const double coarse = error_at(100, 1), fine = error_at(1600, 2);
  std::printf("[ figures  ] Fig. 3 in R^4, 300 points on S^3, R=0.5: error %.4f at N/#P=100, %.4f at 1600 (ratio %.2f)\n",
              coarse, fine, coarse / fine);
  EXPECT_GT(coarse / fine, 3.2);
  EXPECT_LT(coarse / fine, 5.0);
  // The constant c of error ≈ c/√(N/#P) is not derived (docs/method.md): measured 2.4–3.3 in 3D
  // and 3.0 here. The bound states it with some room; the rate above is the check.
  EXPECT_LT(fine, 4.0 / 40.0);
}

// Two half-hyperplanes of R^d meeting along F = {x_{d−2} = x_{d−1} = 0} at a right angle:
// A = {x_{d−1} = 0, x_{d−2} ≥ 0} and B = {x_{d−2} = 0, x_{d−1} ≥ 0}, F's coordinates in [−h, h]^{d−2}
// and the distance t to F in [0, h]. The normal cone at F is the quarter plane of the last two
// axes (external angle α = 90°): by Lemma 7.2 the crease gives l1, l2 ∝ α ± sin α, so
// l2/Σl → (α − sin α)/(2α) = 0.18 there, and l2 ≈ 0 on the faces.
void check_hyper_crease(int d, int per_sheet, double half_width, double depth, double offset_radius,
                        double convolution_radius, double margin_spacings, double min_angle_degrees) {
  std::mt19937 random(7 + d);
  std::uniform_real_distribution<double> along(-half_width, half_width), away(0.0, depth);
  PointsNd points(2 * per_sheet, d);
  Eigen::VectorXd distance_to_crease(points.rows()), distance_to_border(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    points.row(i).setZero();
    double border = half_width;
    for (int k = 0; k < d - 2; ++k) {
      points(i, k) = along(random);
      border = std::min(border, half_width - std::abs(points(i, k)));
    }
    const double t = away(random);
    points(i, i < per_sheet ? d - 2 : d - 1) = t;
    distance_to_crease[i] = t;
    distance_to_border[i] = std::min(border, depth - t);
  }
  const double spacing = std::pow(std::pow(2 * half_width, d - 2) * depth / per_sheet, 1.0 / (d - 1));
  const CovarianceListNd vcm = ray_vcm(points, offset_radius, {.direction_count = 64});
  // §7.2: a crease point has l2/Σl ≥ T, T = ½(α − sin α)/α for the smallest angle α sought (the
  // crease here is 90°: l2/Σl → 0.18). The faces' floor is the cells' width across the normal,
  // ≈ δ²/R² (docs/method.md), larger in 5D where δ/R is larger at a testable size.
  const double alpha = min_angle_degrees * std::numbers::pi / 180.0;
  const double threshold = 0.5 * (alpha - std::sin(alpha)) / alpha;
  const AnalysisNd analysis =
      analyze_nd(points, convolve_nd(points, vcm, convolution_radius), {.small_eigenvalue_threshold = threshold});
  int crease_checked = 0, face_checked = 0, crease_found = 0, face_quiet = 0, crease_two = 0, face_one = 0;
  double crease_score = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (distance_to_border[i] < convolution_radius + margin_spacings * spacing) continue;  // open borders look like creases
    if (distance_to_crease[i] < convolution_radius / 3) {
      ++crease_checked;
      crease_found += analysis.edge_scores[i] >= threshold;
      crease_two += analysis.normal_cone_dimensions[i] == 2;
      crease_score += analysis.edge_scores[i];
      // The edge direction space is F: e1, e2 span the last two axes.
      const Eigen::MatrixXd& e = analysis.eigenvectors[static_cast<std::size_t>(i)];
      EXPECT_GT(e.block(d - 2, 0, 2, 2).determinant() * e.block(d - 2, 0, 2, 2).determinant(), 0.9) << i;
    } else if (distance_to_crease[i] > convolution_radius + margin_spacings * spacing) {
      ++face_checked;
      face_quiet += analysis.edge_scores[i] < threshold;
      face_one += analysis.normal_cone_dimensions[i] == 1;
    }
  }
  std::printf("[ figures  ] hyper-crease in R^%d (%d points, spacing %.3f, R=%g, r=%g, T=%.4f): %d/%d crease points with l2/sum >= T (mean %.3f; %d with 2 large eigenvalues), %d/%d face points below T (%d with 1)\n",
              d, static_cast<int>(points.rows()), spacing, offset_radius, convolution_radius, threshold, crease_found, crease_checked,
              crease_score / std::max(1, crease_checked), crease_two, face_quiet, face_checked, face_one);
  ASSERT_GT(crease_checked, 10);
  ASSERT_GT(face_checked, 10);
  EXPECT_EQ(crease_found, crease_checked);
  EXPECT_EQ(face_quiet, face_checked);
}

TEST(MonteCarloAnyDimension, HyperCreaseDetectedInFourDimensions) { check_hyper_crease(4, 4500, 1.0, 1.5, 0.6, 0.3, 2.0, 30.0); }

TEST(MonteCarloAnyDimension, HyperCreaseDetectedInFiveDimensions) { check_hyper_crease(5, 5500, 1.0, 1.6, 0.8, 0.4, 1.0, 60.0); }

}  // namespace
}  // namespace vcm
