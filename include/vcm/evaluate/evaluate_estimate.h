// include/vcm/evaluate/evaluate_estimate.h — accuracy of a `vcm estimate` output against the
// ground truth written by `vcm sample` (docs/ground_truth.md), row by row.
//
// In: the estimate (columns of conventions.md: nx ny nz; d1x.. d2z, k1 k2, edge ex ey ez when
// present), the ground truth (true_nx ..., same rows in the same order) and, for the feature
// metrics, the dense real-feature set of `vcm sample --features`. Out: an EvaluationReport.
#pragma once

#include "vcm/evaluate/oriented_set_distances.h"
#include "vcm/io/point_cloud.h"

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace vcm {

/// Summary of per-point errors. With count 0 every figure is NaN.
struct ErrorSummary {
  std::size_t count = 0;  //!< points that entered the figures
  double mean = kUnset;
  double rms = kUnset;  //!< √(mean of squares)
  double p95 = kUnset;  //!< 95th percentile, linear between order statistics (NumPy's default)
  double max = kUnset;
};

/// Summarises `values` (any order; none may be NaN).
[[nodiscard]] ErrorSummary summarize_errors(std::vector<double> values);

/// Point-wise edge detection at a distance D: a point is a real edge point when its true
/// feature_distance <= D; precision = TP / detected, recall = TP / real, F1 their harmonic mean
/// (NaN where a denominator is 0).
struct EdgeDetectionScores {
  double distance = 0.0;  //!< D
  std::size_t detected = 0, real = 0, true_positives = 0;
  double precision = kUnset, recall = kUnset, f1 = kUnset;
};

/// @param[in] detected           #P flags (edge == 1)
/// @param[in] feature_distances  #P true distances to the sharp edges (+inf: none)
/// @param[in] distance           D >= 0
[[nodiscard]] EdgeDetectionScores edge_detection_scores(const std::vector<bool>& detected,
                                                        const Eigen::VectorXd& feature_distances,
                                                        double distance);

/// Options of evaluate_estimate(); the defaults live here and nowhere else.
struct EvaluateOptions {
  double edge_distance = 0.05;  //!< D of edge_detection_scores()
  /// Normal, direction and curvature figures use this fraction of the points, those farthest
  /// from the open border (ground-truth boundary_distance; §6.1 keeps 90%). 1 = every point.
  double keep_fraction = 1.0;
};

/// What evaluate_estimate() measured; a section is empty when its columns are missing.
struct EvaluationReport {
  std::size_t point_count = 0;  //!< rows of both files
  std::size_t kept_count = 0;   //!< rows kept by keep_fraction
  ErrorSummary normal_angle_degrees;  //!< unoriented angle (nx ny nz, true_n), degrees
  std::size_t invalid_normals = 0;    //!< kept rows whose estimated normal is not finite/zero
  std::optional<ErrorSummary> first_direction_degrees;   //!< ∠(d1, true_d1), unoriented
  std::optional<ErrorSummary> second_direction_degrees;  //!< ∠(d2, true_d2), unoriented
  std::optional<ErrorSummary> k1_relative;  //!< |k1 − |true_k1|| / |true_k1|, true_k1 ≠ 0
  std::optional<ErrorSummary> k2_relative;  //!< |k2 − |true_k2|| / |true_k2|, true_k2 ≠ 0
  /// |(k1 + k2) − (|true_k1| + |true_k2|)| / (|true_k1| + |true_k2|), where the latter ≠ 0
  std::optional<ErrorSummary> mean_abs_curvature_relative;
  std::optional<EdgeDetectionScores> edges;                //!< with an `edge` column
  std::optional<OrientedSetDistances> detected_to_real;    //!< δ∞, δ₁, α₁ (D → R)
  std::optional<OrientedSetDistances> real_to_detected;    //!< δ′∞, δ′₁, α′₁ (R → D)
};

/// Compares an estimate with its ground truth, row by row.
///
/// Rows whose true value is NaN (undefined direction, mesh curvature) are left out of that
/// figure; so are rows whose estimate is not finite (counted in invalid_normals for normals).
/// The feature sets are D = rows with edge = 1, at the estimate's x y z, directed by ex ey ez,
/// and R = real_features.
///
/// @param[in] estimate       x y z, nx ny nz; optional d1x d1y d1z d2x d2y d2z, k1 k2, edge, ex ey ez
/// @param[in] ground_truth   x y z, true_nx ..., the columns of docs/ground_truth.md
/// @param[in] real_features  the dense sampling of the true sharp edges, or nullptr
/// @param[in] options        edge distance and kept fraction
/// @throws vcm::InputError naming the missing column, or when the row counts differ or a row's
///         x y z differ (more than 1e-6 (1 + |p|)): the files are not the same cloud in the same order
/// @throws std::invalid_argument naming the option: edge_distance < 0, keep_fraction not in (0, 1]
[[nodiscard]] EvaluationReport evaluate_estimate(const PointCloud& estimate,
                                                 const PointCloud& ground_truth,
                                                 const OrientedSet* real_features,
                                                 const EvaluateOptions& options = {});

}  // namespace vcm
