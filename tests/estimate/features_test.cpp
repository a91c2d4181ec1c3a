// tests/estimate/features_test.cpp — sharp edges, corners and open borders (§7.1.1, §7.2, §7.2.1)
// against Lemma 7.2, the cone moments, the first-order crease profile and sampled shapes whose
// features are known exactly (folded rectangle of §7.3.2, cube).
#include "vcm/estimate/features.h"

#include "support/analytic_surfaces.h"
#include "support/crease_model.h"
#include "support/shapes.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/sample/sample_shapes.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

double radians(double degrees) { return degrees * kPi / 180.0; }

// Lemma 7.2 by quadrature: the covariance of the planar sector {ρ(cos θ, sin θ): ρ ≤ 1, 0 ≤ θ ≤ α}.
double sector_score(double alpha) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  const int steps = 100000;
  for (int k = 0; k < steps; ++k) {
    const double theta = (k + 0.5) * alpha / steps;
    const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
    m += u * u.transpose() * (alpha / steps) / 4.0;  // ∫_0^1 ρ³ dρ = 1/4
  }
  const Eigen::Vector2d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
  return l[0] / l.sum();
}

TEST(Features, ThresholdForAngleIsLemma72) {
  for (const double degrees : {2.0, 10.0, 30.0, 60.0, 90.0, 135.0, 180.0}) {
    SCOPED_TRACE(degrees);
    const double alpha = radians(degrees);
    EXPECT_NEAR(threshold_for_angle(alpha), sector_score(alpha), 1e-9);
    EXPECT_NEAR(angle_for_threshold(threshold_for_angle(alpha)), alpha, 1e-9);
    // The paper's α ≥ 2√3 T^½ is the leading term: r(α) = α²/12 − α⁴/240 + O(α⁶), so α²/12
    // overestimates r by α²/20 relative.
    if (degrees <= 30.0)
      EXPECT_NEAR(alpha * alpha / 12.0 / threshold_for_angle(alpha) - 1.0, alpha * alpha / 20.0, 0.02 * std::pow(alpha, 4));
  }
  EXPECT_DOUBLE_EQ(threshold_for_angle(kPi), 0.5);
  EXPECT_DOUBLE_EQ(angle_for_threshold(0.7), kPi);
  EXPECT_THROW((void)threshold_for_angle(0.0), std::invalid_argument);
  EXPECT_THROW((void)threshold_for_angle(4.0), std::invalid_argument);
  EXPECT_THROW((void)angle_for_threshold(0.0), std::invalid_argument);
}

// §7.1.1 by quadrature over directions: l3/Σ of ∫ ω ωᵀ dω over a circular cone, and the octant.
TEST(Features, CornerThresholdIsConeMoment) {
  auto cone_score = [](double half_angle) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    const int steps = 2000;
    for (int i = 0; i < steps; ++i)
      for (int j = 0; j < 64; ++j) {
        const double theta = (i + 0.5) * half_angle / steps, phi = (j + 0.5) * 2 * kPi / 64;
        const Eigen::Vector3d w(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        m += w * w.transpose() * std::sin(theta) * (half_angle / steps) * (2 * kPi / 64);
      }
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();
    return l[0] / l.sum();
  };
  for (const double degrees : {10.0, 30.0, 90.0, 180.0}) {
    SCOPED_TRACE(degrees);
    EXPECT_NEAR(corner_threshold_for_angle(radians(degrees)), cone_score(radians(degrees) / 2), 1e-6);
  }
  // Cube corner: the octant, ∫ωᵢ² = π/6 and ∫ωᵢωⱼ = 1/3 over it (so R⁵/5 times π/30, 1/15).
  Eigen::Matrix3d octant = Eigen::Matrix3d::Constant(1.0 / 3.0);
  octant.diagonal().setConstant(kPi / 6.0);
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(octant).eigenvalues();
  EXPECT_NEAR(l[0] / l.sum(), 0.12113, 1e-5);
  EXPECT_NEAR(l[0], l[1], 1e-12) << "isotropic normal cone: l2 = l3";
}

struct FoldedRun {
  testing::FoldedRectangle fold;
  CovarianceList vcm;
  Analysis analysis;
};

FoldedRun folded_run(double degrees, double R, double r) {
  FoldedRun run{testing::folded_rectangle(30000, radians(degrees), 1.0, 2.0, 5), {}, {}};
  run.vcm = compute_vcm(run.fold.positions, R);
  run.analysis = analyze(run.fold.positions, convolve(run.fold.positions, run.vcm, r));
  return run;
}

struct Scores {
  double precision, recall, f1;
};

// Point-wise: the true edge points are those within r of the crease (in the surface).
Scores pointwise(const FoldedRun& run, const Features& f, double r) {
  int tp = 0, fp = 0, fn = 0;
  for (Eigen::Index i = 0; i < f.edge.size(); ++i) {
    const bool truth = run.fold.crease_distance[i] <= r, detected = f.edge[i] != 0;
    tp += truth && detected, fp += !truth && detected, fn += truth && !detected;
  }
  const double precision = tp / double(tp + fp), recall = tp / double(tp + fn);
  return {precision, recall, 2 * precision * recall / (precision + recall)};
}

// Oriented-set style (§7.3.1): a detected point is right if it is within r of the crease; the
// crease (sampled every r/25) is recalled where a detected point lies within r.
Scores set_based(const FoldedRun& run, const Features& f, double r) {
  int right = 0, detected = 0, recalled = 0, samples = 0;
  for (Eigen::Index i = 0; i < f.edge.size(); ++i)
    if (f.edge[i]) ++detected, right += run.fold.crease_distance[i] <= r;
  for (double y = -1.0; y <= 1.0; y += r / 25, ++samples) {
    bool found = false;
    for (Eigen::Index i = 0; i < f.edge.size() && !found; ++i)
      found = f.edge[i] && (run.fold.positions.row(i) - Eigen::RowVector3d(0, y, 0)).norm() <= r;
    recalled += found;
  }
  const double precision = right / double(detected), recall = recalled / double(samples);
  return {precision, recall, 2 * precision * recall / (precision + recall)};
}

// Issue acceptance: the folded rectangle at 10° external angle is detected with F1 ≥ 0.95 at
// distance r, and its open border is not an edge.
TEST(Features, FoldedRectangleTenDegrees) {
  const double R = 0.5, r = 0.05;  // B(p, r) ∩ S holds ≈ 59 of the 30000 points
  const FoldedRun run = folded_run(10.0, R, r);
  // T from the angle (§7.2.1): every point of the crease line is detected.
  const double line_threshold = threshold_for_angle(radians(10.0));
  // T at which the first-order profile crosses 0.95 r: the band within r is detected point-wise.
  const double band_threshold = testing::crease_edge_score(radians(10.0), 0.95, r / R);
  for (const double threshold : {line_threshold, band_threshold}) {
    SCOPED_TRACE(threshold);
    const Features f = features(run.fold.positions, run.vcm, run.analysis, r, {.threshold = threshold});
    const Scores set = set_based(run, f, r), point = pointwise(run, f, r);
    RecordProperty("set_f1_T" + std::to_string(threshold), std::to_string(set.f1));
    RecordProperty("pointwise_f1_T" + std::to_string(threshold), std::to_string(point.f1));
    EXPECT_GE(set.f1, 0.95) << "precision " << set.precision << " recall " << set.recall;
    if (threshold == band_threshold) EXPECT_GE(point.f1, 0.95) << "precision " << point.precision << " recall " << point.recall;
    int border_edges = 0, raw_border_edges = 0, border_band = 0;
    double direction = 0.0;
    for (Eigen::Index i = 0; i < f.edge.size(); ++i) {
      const bool near_border = run.fold.border_distance[i] <= r && run.fold.crease_distance[i] > r;
      border_band += near_border;
      border_edges += near_border && f.edge[i];
      raw_border_edges += near_border && run.analysis.edge_scores[i] >= threshold;  // the CGAL-style rule
      if (f.edge[i]) direction += std::abs(f.edge_directions.row(i).dot(run.fold.crease_direction.transpose()));
    }
    EXPECT_EQ(border_edges, 0) << "no point of the border band is a sharp edge";
    EXPECT_GT(raw_border_edges, 0.9 * border_band) << "edge_score alone flags the border band";
    EXPECT_LT(std::acos(std::min(1.0, direction / f.edge.sum())) * 180 / kPi, 2.0) << "ex ey ez along the crease";
  }
  // The boundary band: every point within 0.9 r of the border, none farther than 1.5 r.
  const Features f = features(run.fold.positions, run.vcm, run.analysis, r, {.threshold = line_threshold});
  int inner = 0, inner_flagged = 0, outer_flagged = 0;
  for (Eigen::Index i = 0; i < f.boundary.size(); ++i) {
    if (run.fold.border_distance[i] <= 0.9 * r) ++inner, inner_flagged += f.boundary[i];
    if (run.fold.border_distance[i] > 1.5 * r) outer_flagged += f.boundary[i];
  }
  EXPECT_GE(inner_flagged, 0.99 * inner);
  EXPECT_EQ(outer_flagged, 0);
}

// Results do not depend on the thread count: the border samples' neighbours are searched a leaf
// at a time with a reach guessed from the leaf before, which changes the work a thread does, not
// the samples found nor their order. On the folded rectangle, open borders and a crease.
TEST(Features, SameForOneAndTwoThreads) {
  const double r = 0.05;
  const FoldedRun run = folded_run(10.0, 0.5, r);
  const double threshold = threshold_for_angle(radians(10.0));
  const Features one = features(run.fold.positions, run.vcm, run.analysis, r, {.threshold = threshold, .threads = 1});
  const Features two = features(run.fold.positions, run.vcm, run.analysis, r, {.threshold = threshold, .threads = 2});
  ASSERT_GT(one.border_samples.sum(), 0);
  ASSERT_GT(one.edge.sum(), 0);
  EXPECT_EQ(one.border_samples, two.border_samples);
  EXPECT_EQ(one.boundary, two.boundary);
  EXPECT_EQ(one.edge, two.edge);
  EXPECT_EQ(one.corner, two.corner);
  EXPECT_EQ(one.edge_scores, two.edge_scores);
  EXPECT_EQ(one.edge_directions, two.edge_directions);
}

// Proposition 7.1 off the crease line: the mean edge score at in-face distance d follows the
// first-order profile (crease cells + face needles) within 8% for d ≤ 0.8 r.
TEST(Features, CreaseProfileFollowsFirstOrderModel) {
  const double R = 0.5, r = 0.05;
  for (const double degrees : {10.0, 30.0}) {
    SCOPED_TRACE(degrees);
    const FoldedRun run = folded_run(degrees, R, r);
    for (int bin = 0; bin < 8; ++bin) {
      SCOPED_TRACE(bin);
      double sum = 0.0;
      int count = 0;
      for (Eigen::Index i = 0; i < run.fold.positions.rows(); ++i) {
        const double x = run.fold.crease_distance[i] / r;
        if (x >= 0.1 * bin && x < 0.1 * (bin + 1) && run.fold.border_distance[i] > 2 * r)
          sum += run.analysis.edge_scores[i], ++count;
      }
      const double model = testing::crease_edge_score(radians(degrees), 0.1 * bin + 0.05, r / R);
      EXPECT_NEAR(sum / count / model, 1.0, 0.08) << "measured " << sum / count << " model " << model;
    }
  }
}

// A cube: corners (§7.1.1) at the vertices, edges along the edges, and the edges-only mode of
// §7.2.1 drops the corners. A closed surface has no border (up to holes of the random sampling).
TEST(Features, CubeEdgesCornersAndEdgesOnly) {
  const double R = 0.5, r = 0.1;
  const Points points = testing::cube_surface_points(30000, 1.0, 3);
  const CovarianceList vcm = compute_vcm(points, R);
  const Analysis analysis = analyze(points, convolve(points, vcm, r));
  const Features all = features(points, vcm, analysis, r);
  const Features edges_only = features(points, vcm, analysis, r, {.edges_only = true});
  int vertex = 0, vertex_corner = 0, vertex_edge_only = 0, far_corner = 0, edge = 0, edge_flag = 0, edge_only_flag = 0, face_flag = 0;
  double direction = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Vector3d gap = (points.row(i).transpose().cwiseAbs() - Eigen::Vector3d::Ones()).cwiseAbs();
    std::sort(gap.data(), gap.data() + 3);  // gap[0] = 0 on the face; gap[1] = distance to the edge
    const double to_edge = gap[1], to_vertex = std::hypot(gap[1], gap[2]);
    if (to_vertex < 0.5 * r) ++vertex, vertex_corner += all.corner[i], vertex_edge_only += edges_only.edge[i];
    // A corner is also an edge point whose B(p, r) holds edge points of a second crease (step 4):
    // within r of one edge and 2r of the other (the bands are r wide), i.e. to_vertex ≤ √5 r.
    if (to_vertex > 2.25 * r) far_corner += all.corner[i];
    if (to_edge < 0.5 * r && to_vertex > 2.25 * r) {
      ++edge, edge_flag += all.edge[i], edge_only_flag += edges_only.edge[i];
      // The edge runs along the one coordinate that is far from ±1.
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      Eigen::Index along = 0;
      (1.0 - points.row(i).cwiseAbs().array()).maxCoeff(&along);
      axis[along] = 1.0;
      direction += std::acos(std::min(1.0, std::abs(all.edge_directions.row(i).dot(axis.transpose())))) * 180 / kPi;
    }
    if (to_edge > 1.5 * r) face_flag += all.edge[i] + all.corner[i];
  }
  EXPECT_EQ(vertex_corner, vertex);
  EXPECT_EQ(far_corner, 0);
  EXPECT_EQ(edge_flag, edge);
  EXPECT_EQ(edge_only_flag, edge);
  EXPECT_EQ(vertex_edge_only, 0) << "edges-only mode leaves the corners out";
  EXPECT_EQ(face_flag, 0);
  EXPECT_LT(direction / edge, 2.0);
  EXPECT_LT(all.boundary.sum(), 0.005 * points.rows());
}

// The cell-axis thresholds (features.h) from their models by quadrature: the fraction of a disc
// beyond a chord at half its radius, and a ring of unit normals at α/2 from their axis.
TEST(Features, AxisThresholdsAreTheirModels) {
  const int steps = 200000;
  double beyond = 0.0;  // area of {x > ½} in the unit disc, by strips
  for (int k = 0; k < steps; ++k) {
    const double x = 0.5 + (k + 0.5) * 0.5 / steps;
    beyond += 2.0 * std::sqrt(1.0 - x * x) * 0.5 / steps;
  }
  const double f = beyond / kPi;
  for (const double degrees : {10.0, 30.0, 60.0, 90.0}) {
    const double alpha = radians(degrees);
    const Eigen::Vector2d u(1.0, 0.0), v(std::cos(alpha), std::sin(alpha));
    const Eigen::Matrix2d m = (1.0 - f) * u * u.transpose() + f * v * v.transpose();
    const Eigen::Vector2d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
    EXPECT_NEAR(axis_threshold_for_angle(alpha), l[0] / l.sum(), 1e-9) << degrees;
    Covariance ring = Covariance::Zero();
    for (int k = 0; k < 3600; ++k) {
      const double phi = 2.0 * kPi * k / 3600;
      const Eigen::Vector3d n(std::sin(alpha / 2) * std::cos(phi), std::sin(alpha / 2) * std::sin(phi), std::cos(alpha / 2));
      ring += n * n.transpose() / 3600.0;
    }
    const Eigen::Vector3d c = Eigen::SelfAdjointEigenSolver<Covariance>(ring).eigenvalues();
    EXPECT_NEAR(axis_corner_threshold_for_angle(alpha), c[0] / c.sum(), 1e-9) << degrees;
  }
  EXPECT_NEAR(axis_threshold_for_angle(radians(30.0)), 0.0410, 5e-5);
}

// The default regime R <= r (FeatureMeasure::CellAxes) on the cube: the creases' band found,
// the faces left alone, the vertices corners; with edges only, no point near a vertex is an edge.
TEST(Features, CellAxesCubeEdgesCornersAndFaces) {
  const double R = 0.1, r = 0.1;
  const Points points = testing::cube_surface_points(30000, 1.0, 3);
  const CovarianceList vcm = compute_vcm(points, R);
  const Analysis analysis = analyze(points, convolve(points, vcm, r));
  const Features all = features(points, vcm, analysis, r, {.measure = FeatureMeasure::CellAxes});
  const Features edges_only =
      features(points, vcm, analysis, r, {.edges_only = true, .measure = FeatureMeasure::CellAxes});
  int vertex = 0, vertex_corner = 0, vertex_edge_only = 0, edge = 0, edge_flag = 0, face = 0, face_flag = 0;
  double direction = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Vector3d gap = (points.row(i).transpose().cwiseAbs() - Eigen::Vector3d::Ones()).cwiseAbs();
    std::sort(gap.data(), gap.data() + 3);
    const double to_edge = gap[1], to_vertex = std::hypot(gap[1], gap[2]);
    if (to_vertex < 0.5 * r) ++vertex, vertex_corner += all.corner[i], vertex_edge_only += edges_only.edge[i];
    if (to_edge < 0.5 * r && to_vertex > 2 * r) {
      ++edge, edge_flag += all.edge[i];
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      Eigen::Index along = 0;
      (1.0 - points.row(i).cwiseAbs().array()).maxCoeff(&along);
      axis[along] = 1.0;
      direction += std::acos(std::min(1.0, std::abs(all.edge_directions.row(i).dot(axis.transpose())))) * 180 / kPi;
    }
    if (to_edge > 1.5 * r) ++face, face_flag += all.edge[i] + all.corner[i];
  }
  // The few samples at the vertex have cone-shaped cells whose single axis (the diagonal)
  // outweighs the faces' in A_r: a point within r/2 of it may be neither flagged (11 of 69 here).
  EXPECT_GE(vertex_corner, 0.8 * vertex) << vertex_corner << " of " << vertex;
  EXPECT_EQ(vertex_edge_only, 0);
  EXPECT_GE(edge_flag, 0.98 * edge) << edge_flag << " of " << edge;
  EXPECT_EQ(face_flag, 0) << "of " << face;
  EXPECT_LT(direction / edge, 2.0);
}

// A smooth surface is not flagged, clean or noisy, at the default radii: a torus whose tube
// curvature 1/b = 2.5 gives κr = 0.25 to 0.4 (a bend the single-scale tests call a crease).
TEST(Features, CellAxesSmoothTorusHasNoEdges) {
  for (const double noise : {0.0, 0.005}) {
    testing::SurfaceSample torus = testing::torus_sample(20000, 1.0, 0.4, 6);
    std::mt19937 generator(8);
    std::normal_distribution<double> gaussian(0.0, noise > 0.0 ? noise : 1.0);
    if (noise > 0.0)
      for (Eigen::Index i = 0; i < torus.positions.rows(); ++i)
        torus.positions.row(i) += Eigen::RowVector3d(gaussian(generator), gaussian(generator), gaussian(generator));
    const double r = 0.1, R = 0.1;  // B(p, r) holds ≈ 70 points
    const CovarianceList vcm = compute_vcm(torus.positions, R);
    const Analysis analysis = analyze(torus.positions, convolve(torus.positions, vcm, r));
    const Features flags = features(torus.positions, vcm, analysis, r, {.measure = FeatureMeasure::CellAxes});
    const Features paper = features(torus.positions, vcm, analysis, r);
    EXPECT_LT(flags.edge.sum(), 0.01 * torus.positions.rows()) << "noise " << noise;
    // The paper's test on the same matrices, for contrast: the cells' cross-sections flag them.
    EXPECT_GT(paper.edge.sum(), 0.5 * torus.positions.rows()) << "noise " << noise;
  }
}

// The distinct ends of a shape's sharp edges (the icosahedron's 12 vertices).
std::vector<Eigen::Vector3d> edge_ends(const GroundTruthSample& shape) {
  std::vector<Eigen::Vector3d> ends;
  for (const LineSegment& edge : shape.sharp_edges)
    for (const Eigen::Vector3d& end : {edge.start, edge.end})
      if (std::none_of(ends.begin(), ends.end(), [&](const Eigen::Vector3d& v) { return (v - end).norm() < 1e-9; }))
        ends.push_back(end);
  return ends;
}

// The distance from a vertex to its nearest edge point, largest over the vertices.
double farthest_vertex_gap(const Points& points, const Features& flags, const std::vector<Eigen::Vector3d>& vertices) {
  double farthest_gap = 0.0;
  for (const Eigen::Vector3d& vertex : vertices) {
    double gap = 1e9;
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      if (flags.edge[i] != 0) gap = std::min(gap, (points.row(i).transpose() - vertex).norm());
    farthest_gap = std::max(farthest_gap, gap);
  }
  return farthest_gap;
}

// features() with one thread and with two write the same flags and directions.
void expect_same_for_one_and_two_threads(const Points& points, const CovarianceList& vcm, const Analysis& analysis,
                                         double r, const FeatureOptions& options) {
  FeatureOptions one_thread = options, two_threads = options;
  one_thread.threads = 1;
  two_threads.threads = 2;
  const Features one = features(points, vcm, analysis, r, one_thread), two = features(points, vcm, analysis, r, two_threads);
  EXPECT_EQ(one.edge, two.edge);
  EXPECT_EQ(one.corner, two.corner);
  EXPECT_EQ(one.edge_directions, two.edge_directions);
}

// Near a vertex B(p, r) holds two or more creases and e3 follows none: those points are corners,
// so with edges only the remaining edge points keep the direction of their crease. The
// icosahedron of Table 2 (five creases meet at 60°), with the points that the l2/l3 test alone
// keeps (§7.2.1, the rule before step 4) for contrast.
TEST(Features, SeveralCreasesMakeCorners) {
  const double R = 2.0, r = 0.1;
  const GroundTruthSample ico = sample_shape(Shape::Icosahedron, 30000, {});
  const Points& points = ico.positions;
  const CovarianceList vcm = compute_vcm(points, R);
  const Analysis analysis = analyze(points, convolve(points, vcm, r));
  const FeatureOptions options{.edges_only = true};
  const Features edges_only = features(points, vcm, analysis, r, options);
  double kept = 0.0, ratio_only = 0.0;
  int kept_count = 0, ratio_only_count = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double to_vertex = 1e9;
    for (const LineSegment& edge : ico.sharp_edges)
      to_vertex = std::min({to_vertex, (points.row(i).transpose() - edge.start).norm(), (points.row(i).transpose() - edge.end).norm()});
    if (to_vertex > 2 * r || ico.feature_distances[i] > 0.5 * r) continue;  // on a crease, near a vertex
    const auto deviation = [&](const Points& directions) {
      return std::acos(std::min(1.0, std::abs(directions.row(i).dot(ico.feature_directions.row(i))))) * 180 / kPi;
    };
    const Eigen::Vector3d l = analysis.eigenvalues.row(i).transpose();
    if (analysis.edge_scores[i] >= options.threshold && l[1] >= options.edge_ratio * l[2])
      ++ratio_only_count, ratio_only += deviation(analysis.edge_directions);
    if (edges_only.edge[i] != 0) ++kept_count, kept += deviation(edges_only.edge_directions);
  }
  std::printf("[several creases] edge points within 2r of an icosahedron vertex: l2/l3 test %d, mean e3 error "
              "%.2f deg; with step 4 %d, %.2f deg\n", ratio_only_count, ratio_only / ratio_only_count, kept_count,
              kept / kept_count);
  EXPECT_GT(kept_count, 0.2 * ratio_only_count) << "the creases still reach towards the vertices";
  EXPECT_LT(kept / kept_count, 0.5 * ratio_only / ratio_only_count);

  // The second look at r/2 (R > r): a point on a crease farther than r / (2 sin 60°) ≈ 0.58r from
  // the vertex has a B(p, r/2) that misses the other creases, so the detected edges reach within
  // about that of every vertex; at r alone they would stop where B(p, r) holds a fifth of a second
  // crease, about 1.15r away.
  const std::vector<Eigen::Vector3d> vertices = edge_ends(ico);
  ASSERT_EQ(vertices.size(), 12U);
  for (const Eigen::Vector3d& vertex : vertices)
    EXPECT_GT(farthest_vertex_gap(points, edges_only, {vertex}), 0.4 * r) << "B(p, r/2) within 0.4r of a vertex holds other creases";
  const double farthest_gap = farthest_vertex_gap(points, edges_only, vertices);
  std::printf("[several creases] the detected edges reach within %.3g r of every vertex\n", farthest_gap / r);
  EXPECT_LT(farthest_gap, 0.9 * r);

  // The same with one thread and two (the second look's sums and the flags it writes).
  expect_same_for_one_and_two_threads(points, vcm, analysis, r, options);
}

TEST(Features, AlongTheCreaseLines) {
  // Step 5 (R > r) on an icosahedron with noise 0.1 uniform in a ball, r = 0.15 (Table 2's last
  // row): B(p, r/2) holds too few samples against that noise for the second look, and without
  // step 5 the detected edges stop far from the vertices. The crease's direction read farther
  // along its line brings them closer, with a better e3.
  const double R = 2.0, r = 0.15;
  const GroundTruthSample ico = sample_shape(Shape::Icosahedron, 30000, {.noise = 0.1, .seed = 1});
  const Points& points = ico.positions;
  const CovarianceList vcm = compute_vcm(points, R);
  const Analysis analysis = analyze(points, convolve(points, vcm, r));
  const FeatureOptions options{.edges_only = true};
  const Features edges = features(points, vcm, analysis, r, options);
  const double farthest_gap = farthest_vertex_gap(points, edges, edge_ends(ico));
  double error = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (edges.edge[i] != 0)
      error += std::acos(std::min(1.0, std::abs(edges.edge_directions.row(i).dot(ico.feature_directions.row(i))))) * 180 / kPi;
  error /= static_cast<double>(edges.edge.sum());
  std::printf("[along the crease lines] %d edge points, mean e3 error %.2f deg, within %.3g r of every vertex\n",
              edges.edge.sum(), error, farthest_gap / r);
  EXPECT_LT(error, 3.8) << "without step 5: 4.31 deg on this cloud";
  EXPECT_LT(farthest_gap, 0.8 * r);
  expect_same_for_one_and_two_threads(points, vcm, analysis, r, options);
}

TEST(Features, RejectsBadArguments) {
  const Points points = testing::sphere_points(4000, 1.0, 1);  // B(p, 0.2) holds ≈ 40 points
  const CovarianceList vcm = compute_vcm(points, 0.5);
  const Analysis analysis = analyze(points, convolve(points, vcm, 0.2));
  EXPECT_THROW((void)features(points, CovarianceList(10), analysis, 0.2), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.0), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.2, {.threshold = 0.0}), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.2, {.edge_ratio = 0.5}), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.2, {.border_gap = 7.0}), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.2, {.scale_ratio = 1.5}), std::invalid_argument);
  EXPECT_THROW((void)features(points, vcm, analysis, 0.2, {.measure = FeatureMeasure::CellAxes, .min_angle = 0.0}),
               std::invalid_argument);
  // A closed sphere sampled densely: no border, and edge = (edge_score ≥ T) exactly.
  const Features f = features(points, vcm, analysis, 0.2);
  EXPECT_EQ(f.boundary.sum(), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) EXPECT_EQ(f.edge[i], analysis.edge_scores[i] >= FeatureOptions{}.threshold);
}

}  // namespace
}  // namespace vcm
