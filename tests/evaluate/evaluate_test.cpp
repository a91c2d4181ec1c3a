// tests/evaluate/evaluate_test.cpp — evaluate_estimate, oriented_set_distances and the summaries
// on cases whose answers follow by hand: the truth fed back (all errors 0), every normal and
// direction turned by exactly 3°, curvatures scaled by 1.1, tiny oriented sets.
#include "vcm/errors.h"
#include "vcm/evaluate/evaluate_estimate.h"
#include "vcm/sample/sample_shapes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The ground truth of a sample as `vcm sample` writes it (docs/ground_truth.md).
PointCloud ground_truth_cloud(const GroundTruthSample& sample) {
  PointCloud cloud;
  cloud.positions = sample.positions;
  cloud.extra_names = {"true_nx", "true_ny", "true_nz", "true_k1", "true_k2", "true_d1x", "true_d1y",
                       "true_d1z", "true_d2x", "true_d2y", "true_d2z", "feature_distance", "true_ex",
                       "true_ey", "true_ez", "boundary_distance", "band"};
  cloud.extra_values.resize(sample.positions.rows(), 17);
  cloud.extra_values << sample.normals, sample.curvatures, sample.first_directions, sample.second_directions,
      sample.feature_distances, sample.feature_directions, sample.boundary_distances,
      sample.in_band.cast<double>();
  return cloud;
}

/// An estimate with the estimate's column names (conventions.md), taken from the truth.
PointCloud estimate_from_truth(const GroundTruthSample& sample, double edge_distance) {
  PointCloud cloud;
  cloud.positions = sample.positions;
  cloud.extra_names = {"nx", "ny", "nz", "k1", "k2", "d1x", "d1y", "d1z", "d2x", "d2y", "d2z", "edge", "ex", "ey", "ez"};
  cloud.extra_values.resize(sample.positions.rows(), 15);
  const Eigen::VectorXd edge = (sample.feature_distances.array() <= edge_distance).cast<double>();
  cloud.extra_values << -sample.normals, sample.curvatures.cwiseAbs(), sample.first_directions,
      -sample.second_directions, edge, sample.feature_directions;  // signs must not matter
  return cloud;
}

Eigen::Index column(const PointCloud& cloud, const std::string& name) {
  return std::find(cloud.extra_names.begin(), cloud.extra_names.end(), name) - cloud.extra_names.begin();
}

TEST(SummarizeErrors, ByHand) {
  const ErrorSummary summary = summarize_errors({4, 1, 3, 2});
  EXPECT_EQ(summary.count, 4u);
  EXPECT_DOUBLE_EQ(summary.mean, 2.5);
  EXPECT_DOUBLE_EQ(summary.rms, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(summary.p95, 3.85);  // position 0.95 × 3 = 2.85 between 3 and 4
  EXPECT_EQ(summary.max, 4.0);
  EXPECT_TRUE(std::isnan(summarize_errors({}).mean));
}

TEST(LineAngle, UnorientedAndAccurate) {
  EXPECT_NEAR(line_angle_degrees({1, 0, 0}, {-1, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(line_angle_degrees({1, 0, 0}, {0, 3, 0}), 90.0, 1e-12);
  EXPECT_NEAR(line_angle_degrees({1, 0, 0}, {1, -1, 0}), 45.0, 1e-12);
  EXPECT_NEAR(line_angle_degrees({1, 0, 0}, {1, 1e-9, 0}), 1e-9 * 180 / kPi, 1e-20);
  EXPECT_TRUE(std::isnan(line_angle_degrees({0, 0, 0}, {1, 0, 0})));
}

TEST(OrientedSetDistances, TinySetsByHand) {
  // C: (0,0,0) along x, (0,2,0) along y. C′: (0,0,1) along (1,1,0), (0,3,0) along z, (5,0,0) along −x.
  OrientedSet c{Points(2, 3), Points(2, 3)}, d{Points(3, 3), Points(3, 3)};
  c.positions << 0, 0, 0, 0, 2, 0;
  c.directions << 1, 0, 0, 0, 1, 0;
  d.positions << 0, 0, 1, 0, 3, 0, 5, 0, 0;
  d.directions << 1, 1, 0, 0, 0, 1, -1, 0, 0;
  // C → C′: nearest (0,0,1) at 1 (45°), (0,3,0) at 1 (90°).
  const OrientedSetDistances forward = oriented_set_distances(c, d);
  EXPECT_EQ(forward.from_count, 2u);
  EXPECT_EQ(forward.to_count, 3u);
  EXPECT_DOUBLE_EQ(forward.half_hausdorff, 1.0);
  EXPECT_DOUBLE_EQ(forward.mean_distance, 1.0);
  EXPECT_NEAR(forward.mean_angle_degrees, 67.5, 1e-12);
  // C′ → C: (0,0,1) → (0,0,0) at 1 (45°); (0,3,0) → (0,2,0) at 1 (90°); (5,0,0) → (0,0,0) at 5 (0°).
  const OrientedSetDistances backward = oriented_set_distances(d, c);
  EXPECT_DOUBLE_EQ(backward.half_hausdorff, 5.0);
  EXPECT_DOUBLE_EQ(backward.mean_distance, 7.0 / 3.0);
  EXPECT_NEAR(backward.mean_angle_degrees, 45.0, 1e-12);
  EXPECT_TRUE(std::isnan(oriented_set_distances(c, OrientedSet{}).half_hausdorff));
}

TEST(EdgeDetectionScores, ByHand) {
  Eigen::VectorXd distances(5);
  distances << 0.01, 0.2, 0.03, std::numeric_limits<double>::infinity(), 0.05;
  const EdgeDetectionScores scores = edge_detection_scores({true, true, false, false, true}, distances, 0.05);
  EXPECT_EQ(scores.detected, 3u);
  EXPECT_EQ(scores.real, 3u);  // 0.05 <= D counts
  EXPECT_EQ(scores.true_positives, 2u);
  EXPECT_DOUBLE_EQ(scores.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(scores.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(scores.f1, 2.0 / 3.0);
  const EdgeDetectionScores none = edge_detection_scores({false, false, false, false, false}, distances, 0.05);
  EXPECT_TRUE(std::isnan(none.precision));
  EXPECT_EQ(none.recall, 0.0);
}

TEST(EvaluateEstimate, TruthAsEstimateGivesZeroError) {
  const GroundTruthSample sample = sample_shape(Shape::Torus, 3000, {.noise = 0.01, .seed = 2});
  const EvaluationReport report = evaluate_estimate(estimate_from_truth(sample, 0.05), ground_truth_cloud(sample), nullptr);
  EXPECT_EQ(report.point_count, 3000u);
  EXPECT_EQ(report.normal_angle_degrees.count, 3000u);
  EXPECT_EQ(report.normal_angle_degrees.max, 0.0);
  ASSERT_TRUE(report.first_direction_degrees && report.second_direction_degrees);
  EXPECT_EQ(report.first_direction_degrees->count, 3000u);
  EXPECT_EQ(report.first_direction_degrees->max, 0.0);
  EXPECT_EQ(report.second_direction_degrees->max, 0.0);
  ASSERT_TRUE(report.k1_relative && report.k2_relative && report.mean_abs_curvature_relative);
  EXPECT_EQ(report.k1_relative->max, 0.0);
  EXPECT_EQ(report.k2_relative->max, 0.0);
  EXPECT_NEAR(report.mean_abs_curvature_relative->max, 0.0, 1e-15);
  ASSERT_TRUE(report.edges.has_value());
  EXPECT_EQ(report.edges->detected, 0u);  // a torus has no sharp edge
  EXPECT_FALSE(report.detected_to_real.has_value());  // no real features given
}

TEST(EvaluateEstimate, NormalsAndDirectionsTurnedByThreeDegrees) {
  const GroundTruthSample sample = sample_shape(Shape::SinCosSurface, 2000, {.seed = 7});
  PointCloud estimate = estimate_from_truth(sample, 0.0);
  const double angle = 3.0 * kPi / 180;
  std::mt19937 generator(5);
  std::normal_distribution<double> gaussian;
  for (Eigen::Index i = 0; i < estimate.positions.rows(); ++i) {
    const Eigen::Vector3d n = sample.normals.row(i).transpose();
    const Eigen::Vector3d random(gaussian(generator), gaussian(generator), gaussian(generator));
    const Eigen::Vector3d axis = n.cross(random).normalized();  // any axis ⟂ n turns n by the angle
    estimate.extra_values.row(i).segment(column(estimate, "nx"), 3) =
        (Eigen::AngleAxisd(angle, axis) * n).transpose();
    // Turning d1, d2 about n keeps them in the tangent plane and turns each by the angle.
    for (const char* first : {"d1x", "d2x"}) {
      const Eigen::Index c = column(estimate, first);
      const Eigen::Vector3d d = estimate.extra_values.row(i).segment(c, 3).transpose();
      estimate.extra_values.row(i).segment(c, 3) = (Eigen::AngleAxisd(angle, n) * d).transpose();
    }
    estimate.extra_values(i, column(estimate, "k1")) *= 1.1;
    estimate.extra_values(i, column(estimate, "k2")) *= 1.1;
  }
  const EvaluationReport report = evaluate_estimate(estimate, ground_truth_cloud(sample), nullptr);
  for (const ErrorSummary& summary :
       {report.normal_angle_degrees, *report.first_direction_degrees, *report.second_direction_degrees}) {
    EXPECT_NEAR(summary.mean, 3.0, 1e-9);
    EXPECT_NEAR(summary.rms, 3.0, 1e-9);
    EXPECT_NEAR(summary.p95, 3.0, 1e-9);
    EXPECT_NEAR(summary.max, 3.0, 1e-9);
  }
  EXPECT_NEAR(report.k1_relative->mean, 0.1, 1e-12);
  EXPECT_NEAR(report.k2_relative->max, 0.1, 1e-12);
  EXPECT_NEAR(report.mean_abs_curvature_relative->mean, 0.1, 1e-12);
}

TEST(EvaluateEstimate, FeaturesOnTheFoldedRectangle) {
  const double distance = 0.05, spacing = 0.002;
  const GroundTruthSample sample =
      sample_shape(Shape::FoldedRectangle, 20000, {.noise = 0.005, .seed = 4, .fold_angle_degrees = 10});
  const FeatureSampling real = sample_sharp_edges(sample.sharp_edges, spacing);
  const OrientedSet real_set{real.positions, real.directions};
  const EvaluationReport report =
      evaluate_estimate(estimate_from_truth(sample, distance), ground_truth_cloud(sample), &real_set,
                        {.edge_distance = distance});
  ASSERT_TRUE(report.edges && report.detected_to_real && report.real_to_detected);
  EXPECT_EQ(report.edges->precision, 1.0);
  EXPECT_EQ(report.edges->recall, 1.0);
  const OrientedSetDistances& forward = *report.detected_to_real;
  EXPECT_EQ(forward.from_count, report.edges->detected);
  // Each detected point is within D of the fold, and the fold within spacing/2 of a sample.
  EXPECT_LE(forward.half_hausdorff, distance + spacing / 2);
  EXPECT_GT(forward.half_hausdorff, distance - 0.01);
  EXPECT_EQ(forward.mean_angle_degrees, 0.0);  // one straight edge, directions exact
  EXPECT_EQ(report.real_to_detected->mean_angle_degrees, 0.0);
  EXPECT_LT(report.real_to_detected->half_hausdorff, distance);  // the detected band covers the fold
}

TEST(EvaluateEstimate, KeepFractionDropsThePointsNearestTheBorder) {
  const GroundTruthSample sample = sample_shape(Shape::ExpSurface, 2000, {.seed = 9});
  PointCloud estimate = estimate_from_truth(sample, 0.0);
  // Spoil the normal of the 5% of points nearest the border.
  std::vector<Eigen::Index> order(2000);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return sample.boundary_distances(a) < sample.boundary_distances(b); });
  for (int k = 0; k < 100; ++k)
    estimate.extra_values.row(order[k]).segment(column(estimate, "nx"), 3) << 1, 0, 0;
  const PointCloud truth = ground_truth_cloud(sample);
  EXPECT_GT(evaluate_estimate(estimate, truth, nullptr).normal_angle_degrees.max, 10.0);
  const EvaluationReport kept = evaluate_estimate(estimate, truth, nullptr, {.keep_fraction = 0.9});
  EXPECT_EQ(kept.kept_count, 1800u);
  EXPECT_EQ(kept.normal_angle_degrees.max, 0.0);
}

TEST(EvaluateEstimate, MismatchedFilesAndMissingColumnsAreInputErrors) {
  const GroundTruthSample sample = sample_shape(Shape::Sphere, 100, {.seed = 1});
  const PointCloud truth = ground_truth_cloud(sample);
  PointCloud estimate = estimate_from_truth(sample, 0.0);
  PointCloud shifted = estimate;
  shifted.positions(10, 0) += 1e-3;
  EXPECT_THROW((void)evaluate_estimate(shifted, truth, nullptr), InputError);
  PointCloud shorter = estimate;
  shorter.positions.conservativeResize(99, 3);
  shorter.extra_values.conservativeResize(99, Eigen::NoChange);
  EXPECT_THROW((void)evaluate_estimate(shorter, truth, nullptr), InputError);
  PointCloud no_normals = estimate;
  no_normals.extra_names[0] = "normal_x";
  try {
    (void)evaluate_estimate(no_normals, truth, nullptr);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("'nx'"), std::string::npos) << error.what();
  }
  EXPECT_THROW((void)evaluate_estimate(estimate, truth, nullptr, {.keep_fraction = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
