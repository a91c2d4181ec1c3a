// tests/montecarlo/monte_carlo_vcm_test.cpp — Fig. 3 of the paper: the constant that turns its
// output into V(p) (exact for isolated points), convergence to compute_vcm at rate 1/√N, and
// independence from the thread count.
#include "vcm/montecarlo/monte_carlo_vcm.h"

#include "monte_carlo_test_support.h"
#include "vcm/covariance/voronoi_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vcm {
namespace {

double unit_ball_volume(int d) { return std::pow(std::numbers::pi, 0.5 * d) / std::tgamma(0.5 * d + 1.0); }

TEST(MonteCarloVcm, IsolatedPointConvergesToTheBallMomentInAnyDimension) {
  // One point: k = 1 at every step and every x lands in its cell, so V̂ = (ω_d R^d/N) Σ y yᵀ with
  // y uniform in B(0,R): unbiased for ω_d R^{d+2}/(d+2) I, each diagonal entry with standard
  // deviation ω_d R^d √(E y₁⁴ − (E y₁²)²/1)/√N, E y₁² = R²/(d+2), E y₁⁴ = 3R⁴/((d+2)(d+4)).
  const double radius = 0.8;
  const std::int64_t steps = 40000;
  for (int d = 2; d <= 5; ++d) {
    SCOPED_TRACE(d);
    const PointsNd point = PointsNd::Constant(1, d, 0.25);
    const MonteCarloVcm result = monte_carlo_vcm(point, radius, {.sample_count = steps, .seed = 3});
    const double volume = unit_ball_volume(d) * std::pow(radius, d);
    const double second = radius * radius / (d + 2), fourth = 3 * std::pow(radius, 4) / ((d + 2) * (d + 4));
    const double sigma = volume * std::sqrt(fourth - second * second) / std::sqrt(static_cast<double>(steps));
    for (int k = 0; k < d; ++k) EXPECT_NEAR(result.vcm[0](k, k), volume * second, 4.0 * sigma);
    // M = N exactly and |C^R| = ω_d R^d: the constant is exact here.
    EXPECT_DOUBLE_EQ(result.total_weight, static_cast<double>(steps));
    EXPECT_NEAR(result.offset_volume, volume, 1e-12 * volume);
    EXPECT_LT((result.paper_output[0] * result.offset_volume - result.vcm[0]).norm(), 1e-12 * result.vcm[0].norm());
  }
}

TEST(MonteCarloVcm, OffsetVolumeOfOverlappingBallsIsUnbiased) {
  // Two points at distance R in the plane: |C^R| = 2πR² − lens = 2πR² − (2R²acos(1/2) − (R²/2)√3).
  // Each step's 1/k has mean |C^R|/(2πR²); check M within 4 standard deviations (1/k ∈ {½, 1}).
  const double radius = 1.0;
  PointsNd points(2, 2);
  points << 0.0, 0.0, radius, 0.0;
  const std::int64_t steps = 200000;
  const MonteCarloVcm result = monte_carlo_vcm(points, radius, {.sample_count = steps, .seed = 9});
  const double lens = 2.0 * radius * radius * std::acos(0.5) - 0.5 * radius * radius * std::sqrt(3.0);
  const double exact = 2.0 * std::numbers::pi * radius * radius - lens;
  // Per step, 1/k = ½ with probability q = 2·lens/(2πR²), else 1: standard deviation ½√(q(1−q)).
  const double q = lens / (std::numbers::pi * radius * radius);
  const double sigma = 2.0 * std::numbers::pi * radius * radius * 0.5 * std::sqrt(q * (1 - q) / steps);
  EXPECT_NEAR(result.offset_volume, exact, 4.0 * sigma);
}

TEST(MonteCarloVcm, ConvergesToTheExactVcmAtRateOneOverRootN) {
  // 400 points on the unit sphere, R = 0.3: error of the whole measure at N and 16N.
  const Points sphere = [] {
    const PointsNd cloud = testing::hypersphere_points(400, 3, 1.0, 17);
    return Points(cloud);
  }();
  const double radius = 0.3;
  const CovarianceListNd exact = testing::to_nd(compute_vcm(sphere, radius));
  const PointsNd points = testing::to_nd(sphere);
  const std::int64_t base = 400 * 250;
  const double coarse = testing::relative_error(monte_carlo_vcm(points, radius, {.sample_count = base, .seed = 1}).vcm, exact);
  const double fine = testing::relative_error(monte_carlo_vcm(points, radius, {.sample_count = 16 * base, .seed = 2}).vcm, exact);
  std::printf("[ figures  ] Fig. 3, 400 sphere points, R=0.3: error %.4f at N=%lld, %.4f at N=%lld (ratio %.2f, 1/sqrt(N) predicts 4)\n",
              coarse, static_cast<long long>(base), fine, static_cast<long long>(16 * base), coarse / fine);
  EXPECT_GT(coarse / fine, 3.2);
  EXPECT_LT(coarse / fine, 5.0);
  // The error is c/√(N/#P) with c ≈ 2.4 on this cloud (docs/method.md, "Monte-Carlo VCM"): a
  // step's x xᵀ along a needle has relative spread √(E t⁴/(E t²)²) = √(9/5) alone, and the
  // cells, the hit counts and 1/k vary. Bound: c = 3 at 16N = 4000 steps per cell.
  EXPECT_LT(fine, 3.0 / std::sqrt(16.0 * base / 400.0));
}

TEST(MonteCarloVcm, SameResultForAnyThreadCountAndSeedMatters) {
  const PointsNd points = testing::hypersphere_points(300, 4, 1.0, 5);
  const MonteCarloVcmOptions options{.sample_count = 150000, .seed = 77, .threads = 1};
  MonteCarloVcmOptions more = options;
  more.threads = 3;
  MonteCarloVcmOptions other = options;
  other.seed = 78;
  const MonteCarloVcm one = monte_carlo_vcm(points, 0.5, options), three = monte_carlo_vcm(points, 0.5, more);
  const MonteCarloVcm reseeded = monte_carlo_vcm(points, 0.5, other);
  EXPECT_EQ(one.total_weight, three.total_weight);
  for (std::size_t i = 0; i < one.vcm.size(); ++i) ASSERT_EQ(one.vcm[i], three.vcm[i]) << i;
  EXPECT_NE(one.vcm[0], reseeded.vcm[0]);
}

TEST(MonteCarloVcm, CopiesShareTheirSite) {
  PointsNd points = testing::hypersphere_points(50, 3, 1.0, 4);
  PointsNd doubled(51, 3);
  doubled << points, points.row(7);
  const MonteCarloVcm result = monte_carlo_vcm(doubled, 0.4, {.sample_count = 20000});
  EXPECT_EQ(result.vcm[7], result.vcm[50]);
  EXPECT_GT(result.vcm[7].trace(), 0.0);
}

TEST(MonteCarloVcm, RejectsBadInput) {
  const PointsNd points = testing::hypersphere_points(10, 3, 1.0, 4);
  EXPECT_THROW((void)monte_carlo_vcm(points, 0.0), std::invalid_argument);
  EXPECT_THROW((void)monte_carlo_vcm(points, 1.0, {.sample_count = -1}), std::invalid_argument);
  EXPECT_THROW((void)monte_carlo_vcm(PointsNd(3, 1), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
