// tests/montecarlo/ray_vcm_test.cpp — the ray estimator: exact on isolated points, exact exit
// distances whatever the first clips, convergence to compute_vcm (3D) and planar_vcm (2D) faster
// than 1/√M, stratified directions, thread independence.
#include "vcm/montecarlo/ray_vcm.h"
#include "montecarlo/stratified_directions.h"

#include "monte_carlo_test_support.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/planar/planar_vcm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vcm {
namespace {

double unit_ball_volume(int d) { return std::pow(std::numbers::pi, 0.5 * d) / std::tgamma(0.5 * d + 1.0); }

TEST(MonteCarloRayVcm, IsolatedPointHasTheBallMomentTrace) {
  // ρ(ω) = ∞ beyond R, so every ray contributes R^{d+2}/(d+2) ωωᵀ and the trace is exactly
  // |S^{d−1}| R^{d+2}/(d+2) = d ω_d R^{d+2}/(d+2), the trace of ∫_B x xᵀ = ω_d R^{d+2}/(d+2) I.
  // In 2D the equally spaced angles make the whole matrix exact (M ≥ 3).
  const double radius = 0.6;
  for (int d = 2; d <= 6; ++d) {
    SCOPED_TRACE(d);
    const PointsNd point = PointsNd::Constant(1, d, -0.3);
    const Eigen::MatrixXd v = ray_vcm(point, radius, {.direction_count = 64})[0];
    const double ball = unit_ball_volume(d) * std::pow(radius, d + 2) / (d + 2);
    EXPECT_NEAR(v.trace(), d * ball, 1e-12 * d * ball);
    if (d == 2) EXPECT_LT((v - ball * Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-13 * ball);
    if (d == 3) EXPECT_LT((v - ball * Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-2 * ball);  // Fibonacci, M = 64
  }
}

TEST(MonteCarloRayVcm, DirectionsAreUnitAndBalanced) {
  // Σ ωωᵀ/M → I/d. For M independent uniform directions E‖Σ ωωᵀ/M − I/d‖²_F = (1 − 1/d)/M; the
  // stratified sets must do much better: exact in 2D, Fibonacci in 3D, Halton–Gaussian beyond.
  const int count = 512;
  for (int d = 2; d <= 6; ++d) {
    SCOPED_TRACE(d);
    double squared = 0.0;
    for (std::uint64_t stream = 0; stream < 20; ++stream) {
      const Eigen::MatrixXd directions = detail::stratified_directions(d, count, 4, stream);
      EXPECT_LT((directions.rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-14);
      const Eigen::MatrixXd second = directions.transpose() * directions / count;
      squared += (second - Eigen::MatrixXd::Identity(d, d) / d).squaredNorm() / 20.0;
    }
    const double independent = std::sqrt((1.0 - 1.0 / d) / count);
    EXPECT_LT(std::sqrt(squared), (d <= 3 ? 0.01 : 0.5) * independent);
  }
}

TEST(MonteCarloRayVcm, CertificateMakesTheFirstClipsIrrelevant) {
  // With one first clip, most exits come from the certificate rounds; with 60, from the clips.
  // Both must give the exact ρ(ω), hence the same matrices up to rounding.
  const PointsNd points = testing::hypersphere_points(500, 3, 1.0, 21);
  const CovarianceListNd few = ray_vcm(points, 0.4, {.direction_count = 64, .clip_direction_count = 0, .neighbor_count = 1});
  const CovarianceListNd many = ray_vcm(points, 0.4, {.direction_count = 64, .clip_direction_count = 0, .neighbor_count = 60});
  EXPECT_LT(testing::relative_error(few, many), 1e-12);
}

TEST(MonteCarloRayVcm, ConvergesToTheExact3DVcmFasterThanOneOverRootM) {
  const PointsNd cloud = testing::hypersphere_points(400, 3, 1.0, 17);
  const double radius = 0.3;
  const CovarianceListNd exact = testing::to_nd(compute_vcm(Points(cloud), radius));
  const double coarse = testing::relative_error(ray_vcm(cloud, radius, {.direction_count = 128, .clip_direction_count = 0}), exact);
  const double fine = testing::relative_error(ray_vcm(cloud, radius, {.direction_count = 2048, .clip_direction_count = 0}), exact);
  std::printf("[ figures  ] rays, 400 sphere points, R=0.3: error %.5f at M=128, %.5f at M=2048 (ratio %.1f; 1/sqrt(M) would give 4)\n",
              coarse, fine, coarse / fine);
  // The integrand is continuous with kinks along the cell's edges, so stratification gives about
  // M^{-1} (measured 64..4096: the error halves with each doubling); require better than M^{-0.9}.
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(fine, 0.004);
}

TEST(MonteCarloRayVcm, ConvergesToTheExactPlanarVcm) {
  const PointsNd cloud = testing::hypersphere_points(300, 2, 1.0, 8);
  const CovarianceList2 exact2 = planar_vcm(Points2(cloud), 0.2);
  CovarianceListNd exact(exact2.begin(), exact2.end());
  const double coarse = testing::relative_error(ray_vcm(cloud, 0.2, {.direction_count = 256, .clip_direction_count = 0}), exact);
  const double fine = testing::relative_error(ray_vcm(cloud, 0.2, {.direction_count = 4096, .clip_direction_count = 0}), exact);
  std::printf("[ figures  ] rays 2D, 300 circle points: error %.2e at M=256, %.2e at M=4096\n", coarse, fine);
  // Equally spaced angles: M^{-2} once every cell's angular features are resolved; random samples
  // of a circle have very close pairs (thin cells), so the measured rate is ~M^{-1.35}. Require M^{-1}.
  EXPECT_GT(coarse / fine, 16.0);
  EXPECT_LT(fine, 1e-3);
}

TEST(MonteCarloRayVcm, ControlVariateReducesTheErrorOfNeedleCells) {
  // 3000 points on the unit sphere, R = 0.3 ≈ 7 spacings: the cells are needles whose V sits in
  // a small solid angle. At equal certified rays (M = 64) the dense first-clip control variate
  // (M_c = 1024) must cut the error by more than 4 (M_c/M = 16, and the error goes like 1/M).
  const PointsNd cloud = testing::hypersphere_points(3000, 3, 1.0, 31);
  const double radius = 0.3;
  const CovarianceListNd exact = testing::to_nd(compute_vcm(Points(cloud), radius));
  const double plain = testing::relative_error(ray_vcm(cloud, radius, {.direction_count = 64, .clip_direction_count = 0}), exact);
  const double controlled = testing::relative_error(ray_vcm(cloud, radius, {.direction_count = 64, .clip_direction_count = 1024}), exact);
  std::printf("[ figures  ] rays, 3000 sphere points, R=0.3, M=64: error %.4f plain, %.4f with the control variate (M_c=1024)\n",
              plain, controlled);
  EXPECT_LT(controlled, plain / 4.0);
}

TEST(MonteCarloRayVcm, SameResultForAnyThreadCountAndSeedMatters) {
  const PointsNd points = testing::hypersphere_points(400, 5, 1.0, 2);
  const CovarianceListNd one = ray_vcm(points, 0.7, {.direction_count = 128, .seed = 5, .threads = 1});
  const CovarianceListNd three = ray_vcm(points, 0.7, {.direction_count = 128, .seed = 5, .threads = 3});
  const CovarianceListNd other = ray_vcm(points, 0.7, {.direction_count = 128, .seed = 6, .threads = 1});
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], three[i]) << i;
  EXPECT_NE(one[0], other[0]);
}

TEST(MonteCarloRayVcm, CopiesShareTheirSite) {
  const PointsNd points = testing::hypersphere_points(60, 3, 1.0, 4);
  PointsNd doubled(61, 3);
  doubled << points, points.row(9);
  const CovarianceListNd single = ray_vcm(points, 0.4), copies = ray_vcm(doubled, 0.4);
  EXPECT_LT((copies[9] - single[9] / 2.0).norm(), 1e-14 * single[9].norm());
  EXPECT_EQ(copies[9], copies[60]);
}

}  // namespace
}  // namespace vcm
