// tests/segment/segment_test.cpp — §8 end to end on shapes whose smooth patches are known: a cube
// (6), the icosahedron (20), a capped cylinder (3), two far-apart spheres (2); the labels do not
// depend on the thread count nor on the order of the points.
#include "vcm/segment/segment.h"

#include "support/shapes.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/features.h"
#include "vcm/sample/sample_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace vcm {
namespace {

// §7: feature points (edge or corner) of a cloud, with the default threshold (30°).
Eigen::VectorXi detect_features(const Points& points, double offset_radius, double convolution_radius) {
  const CovarianceList vcm = compute_vcm(points, offset_radius);
  const Analysis analysis = analyze(points, convolve(points, vcm, convolution_radius));
  return feature_points(features(points, vcm, analysis, convolution_radius));
}

// The labels reproduce the true patches on the points at least `margin` from every patch border:
// one label per patch there, a different one for each patch, and K patches in all.
void expect_patches(const Segmentation& segmentation, const std::vector<int>& patch, const Eigen::VectorXd& border_distance,
                    double margin, int patch_count) {
  EXPECT_EQ(segmentation.cluster_count, patch_count) << "tau = " << segmentation.persistence_threshold;
  std::map<int, std::set<int>> labels_of_patch, patches_of_label;
  int interior = 0;
  for (std::size_t i = 0; i < patch.size(); ++i) {
    if (border_distance[static_cast<Eigen::Index>(i)] < margin) continue;
    ++interior;
    labels_of_patch[patch[i]].insert(segmentation.labels[static_cast<Eigen::Index>(i)]);
    patches_of_label[segmentation.labels[static_cast<Eigen::Index>(i)]].insert(patch[i]);
  }
  EXPECT_EQ(static_cast<int>(labels_of_patch.size()), patch_count) << "every patch has interior points";
  for (const auto& [p, labels] : labels_of_patch) EXPECT_EQ(labels.size(), 1u) << "patch " << p << " is split";
  for (const auto& [label, patches] : patches_of_label) EXPECT_EQ(patches.size(), 1u) << "label " << label << " spans patches";
  EXPECT_GT(interior, static_cast<int>(patch.size()) / 10) << "the check is not vacuous";
  EXPECT_EQ(segmentation.labels.minCoeff(), 0);
  EXPECT_EQ(segmentation.labels.maxCoeff(), segmentation.cluster_count - 1);
}

// Patches of a polyhedron sample: points with the same true normal.
std::vector<int> patches_by_normal(const GroundTruthSample& sample) {
  std::map<std::tuple<long, long, long>, int> ids;
  std::vector<int> patch(static_cast<std::size_t>(sample.positions.rows()));
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Eigen::Vector3d n = sample.normals.row(i);
    const auto key = std::make_tuple(std::lround(n.x() * 1e6), std::lround(n.y() * 1e6), std::lround(n.z() * 1e6));
    patch[static_cast<std::size_t>(i)] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  return patch;
}

TEST(SegmentPipeline, CubeHasSixPatches) {
  const double R = 0.5, r = 0.12;
  const GroundTruthSample sample = sample_shape(Shape::Cube, 24000, {.seed = 3});
  const Eigen::VectorXi flags = detect_features(sample.positions, R, r);
  const std::vector<int> patch = patches_by_normal(sample);
  const Segmentation rips = segment(sample.positions, flags, {.rips_radius = r});
  expect_patches(rips, patch, sample.feature_distances, 2 * r, 6);
  EXPECT_GT(rips.persistence_threshold, 0.05) << "the gap separates faces (prominence ~0.9) from noise";
  const Segmentation knn = segment(sample.positions, flags, {.graph = GraphKind::Knn, .neighbor_count = 10});
  expect_patches(knn, patch, sample.feature_distances, 2 * r, 6);
  // The CLI's default cap, σ = 5r: the same patches, every finite prominence at most σ.
  const Segmentation capped = segment(sample.positions, flags, {.rips_radius = r, .distance_cap = 5 * r});
  expect_patches(capped, patch, sample.feature_distances, 2 * r, 6);
  const Eigen::VectorXd prominences = capped.diagram.prominences();
  for (const double p : prominences)
    if (std::isfinite(p)) EXPECT_LE(p, 5 * r);
  // g is 0 on the features and grows to about 1 − (band half-width) at the face centres.
  EXPECT_EQ((rips.geodesic_distances.array() == 0).count(), flags.sum());
  EXPECT_GT(rips.geodesic_distances.maxCoeff(), 0.8);
  EXPECT_LT(rips.geodesic_distances.maxCoeff(), 1.0 * 1.1);  // graph paths are at most ~10% longer
}

TEST(SegmentPipeline, IcosahedronHasTwentyPatches) {
  const double R = 0.5, r = 0.08;
  const GroundTruthSample sample = sample_shape(Shape::Icosahedron, 20000, {.seed = 5});
  const Eigen::VectorXi flags = detect_features(sample.positions, R, r);
  const Segmentation segmentation = segment(sample.positions, flags, {.rips_radius = r});
  expect_patches(segmentation, patches_by_normal(sample), sample.feature_distances, 2 * r, 20);
  const Segmentation capped = segment(sample.positions, flags, {.rips_radius = r, .distance_cap = 5 * r});
  expect_patches(capped, patches_by_normal(sample), sample.feature_distances, 2 * r, 20);
}

// A cylinder of radius 0.5 around z, |z| <= 0.6, closed by two discs, uniform by area; patch 0
// the side, 1 the top, 2 the bottom; border distance = to the nearer rim within the surface.
TEST(SegmentPipeline, CappedCylinderHasThreePatches) {
  const double radius = 0.5, half_height = 0.6, R = 0.3, r = 0.07;
  const double side = 2 * std::numbers::pi * radius * 2 * half_height, cap = std::numbers::pi * radius * radius;
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int count = 16000;
  Points points(count, 3);
  std::vector<int> patch(count);
  Eigen::VectorXd border(count);
  for (int i = 0; i < count; ++i) {
    const double pick = uniform(generator) * (side + 2 * cap), angle = 2 * std::numbers::pi * uniform(generator);
    if (pick < side) {
      const double z = half_height * (2 * uniform(generator) - 1);
      points.row(i) << radius * std::cos(angle), radius * std::sin(angle), z;
      patch[i] = 0, border[i] = half_height - std::abs(z);
    } else {
      const double rho = radius * std::sqrt(uniform(generator));
      const bool top = pick < side + cap;
      points.row(i) << rho * std::cos(angle), rho * std::sin(angle), top ? half_height : -half_height;
      patch[i] = top ? 1 : 2, border[i] = radius - rho;
    }
  }
  const Eigen::VectorXi flags = detect_features(points, R, r);
  const Segmentation segmentation = segment(points, flags, {.rips_radius = r});
  expect_patches(segmentation, patch, border, 2 * r, 3);
  expect_patches(segment(points, flags, {.rips_radius = r, .distance_cap = 5 * r}), patch, border, 2 * r, 3);
}

// No features at all: g = +inf everywhere, and each connected component is one segment.
TEST(SegmentPipeline, TwoFarApartSpheresGiveTwoSegments) {
  const double R = 0.5, r = 0.15;
  Points points(16000, 3);
  points.topRows(8000) = testing::sphere_points(8000, 1.0, 1, Eigen::Vector3d(-2.5, 0, 0));
  points.bottomRows(8000) = testing::sphere_points(8000, 1.0, 2, Eigen::Vector3d(2.5, 0.3, 0));
  const Eigen::VectorXi flags = detect_features(points, R, r);
  EXPECT_EQ(flags.sum(), 0);
  const Segmentation segmentation = segment(points, flags, {.rips_radius = r});
  std::vector<int> patch(16000, 0);
  std::fill(patch.begin() + 8000, patch.end(), 1);
  expect_patches(segmentation, patch, Eigen::VectorXd::Ones(16000), 0.0, 2);
  EXPECT_TRUE(std::isinf(segmentation.geodesic_distances.minCoeff()));
  EXPECT_EQ(segmentation.labels[0], 0) << "the sphere with the smallest x comes first";
}

// The labels are the same for any thread count, and a permutation of the points (with their
// flags) permutes the labels: numbering and tie-breaking use positions, not indices.
TEST(SegmentPipeline, StableUnderThreadsAndPointOrder) {
  const double R = 0.5, r = 0.12;
  const GroundTruthSample sample = sample_shape(Shape::Cube, 24000, {.seed = 4});
  const Points& points = sample.positions;
  const Eigen::VectorXi flags = detect_features(points, R, r);
  const Segmentation one = segment(points, flags, {.rips_radius = r, .threads = 1});
  const Segmentation two = segment(points, flags, {.rips_radius = r, .threads = 2});
  EXPECT_EQ(one.labels, two.labels);
  EXPECT_EQ(one.geodesic_distances, two.geodesic_distances);
  EXPECT_EQ(one.diagram.births, two.diagram.births);
  EXPECT_EQ(one.diagram.deaths, two.diagram.deaths);
  ASSERT_EQ(one.cluster_count, 6);

  std::vector<int> permutation(points.rows());
  std::iota(permutation.begin(), permutation.end(), 0);
  std::shuffle(permutation.begin(), permutation.end(), std::mt19937(1));
  Points permuted(points.rows(), 3);
  Eigen::VectorXi permuted_flags(points.rows());
  for (int k = 0; k < points.rows(); ++k) {
    permuted.row(k) = points.row(permutation[k]);
    permuted_flags[k] = flags[permutation[k]];
  }
  const Segmentation shuffled = segment(permuted, permuted_flags, {.rips_radius = r});
  ASSERT_EQ(shuffled.cluster_count, one.cluster_count);
  EXPECT_EQ(shuffled.persistence_threshold, one.persistence_threshold);
  int differences = 0;
  for (int k = 0; k < points.rows(); ++k) {
    differences += shuffled.labels[k] != one.labels[permutation[k]];
    ASSERT_EQ(shuffled.geodesic_distances[k], one.geodesic_distances[permutation[k]]);
  }
  EXPECT_EQ(differences, 0);

  // The whole chain from the permuted cloud (features recomputed): the same patches inside.
  const Segmentation recomputed = segment(permuted, detect_features(permuted, R, r), {.rips_radius = r});
  ASSERT_EQ(recomputed.cluster_count, 6);
  int interior_differences = 0;
  for (int k = 0; k < points.rows(); ++k)
    if (sample.feature_distances[permutation[k]] > 2 * r) interior_differences += recomputed.labels[k] != one.labels[permutation[k]];
  EXPECT_EQ(interior_differences, 0);
}

// SegmentOptions::distance_cap on a plane [0,2]×[0,1] cut at x = 1 by a band of feature points:
// with a feature-free gap of width 0.3 in the band, the two halves meet at a saddle of g ≈ 0.15
// (the gap's centre); capping g below that merges them, capping above it or not at all does not,
// and a band without a gap is never bridged (its saddle is g = 0).
TEST(SegmentPipeline, DistanceCapMergesAcrossFeatureGapsWiderThanTwiceTheCap) {
  const double spacing = 0.01, gap = 0.3;
  std::vector<Eigen::Vector3d> grid;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 100; ++j) grid.emplace_back(i * spacing, j * spacing, 0.0);
  Points points(static_cast<Eigen::Index>(grid.size()), 3);
  for (std::size_t i = 0; i < grid.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = grid[i];
  Eigen::VectorXi band(points.rows()), band_with_gap(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    band[i] = std::abs(points(i, 0) - 1.0) < 1.5 * spacing;
    band_with_gap[i] = band[i] && std::abs(points(i, 1) - 0.5) > gap / 2;
  }
  const auto segments = [&](const Eigen::VectorXi& flags, double cap) {
    return segment(points, flags, {.rips_radius = 2 * spacing, .distance_cap = cap, .persistence_threshold = 0.05});
  };
  const double no_cap = std::numeric_limits<double>::infinity();
  const Segmentation uncapped = segments(band_with_gap, no_cap);
  EXPECT_EQ(uncapped.cluster_count, 2);
  const Eigen::VectorXd prominences = uncapped.diagram.prominences();
  // The younger half: its peak, (0 or 2, 0.5) at graph distance ~1.05 from the band's ends,
  // minus the saddle, ~0.15 at the gap's centre.
  double largest = 0.0;
  for (const double p : prominences)
    if (std::isfinite(p)) largest = std::max(largest, p);
  EXPECT_GT(largest, 0.8);
  EXPECT_LT(largest, 1.0);
  EXPECT_EQ(segments(band_with_gap, 0.1).cluster_count, 1) << "cap 0.1 < saddle 0.15: one patch";
  EXPECT_EQ(segments(band_with_gap, 0.3).cluster_count, 2) << "cap 0.3: prominence 0.3 − 0.15 > τ";
  EXPECT_EQ(segments(band, 0.1).cluster_count, 2) << "a closed band keeps the halves apart";
  const Segmentation capped = segments(band, 0.1);
  const int left = capped.labels[0];  // point 0 is (0, 0)
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (points(i, 0) < 0.95) EXPECT_EQ(capped.labels[i], left) << i;
    if (points(i, 0) > 1.05) EXPECT_NE(capped.labels[i], left) << i;
  }
  EXPECT_EQ(capped.geodesic_distances, segments(band, no_cap).geodesic_distances)
      << "g itself is never capped";
}

TEST(SegmentPipeline, RejectsBadArguments) {
  const Points points = testing::sphere_points(100, 1.0, 1);
  EXPECT_THROW((void)segment(points, Eigen::VectorXi::Zero(99), {.rips_radius = 0.1}), std::invalid_argument);
  EXPECT_THROW((void)segment(points, Eigen::VectorXi::Zero(100), {}), std::invalid_argument);  // μ missing
  EXPECT_THROW((void)segment(points, Eigen::VectorXi::Zero(100), {.graph = GraphKind::Knn, .neighbor_count = 0}),
               std::invalid_argument);
  EXPECT_THROW((void)segment(points, Eigen::VectorXi::Zero(100), {.rips_radius = 0.1, .persistence_threshold = -1}),
               std::invalid_argument);
  for (const double cap : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW((void)segment(points, Eigen::VectorXi::Zero(100), {.rips_radius = 0.1, .distance_cap = cap}),
                 std::invalid_argument);
}

}  // namespace
}  // namespace vcm
