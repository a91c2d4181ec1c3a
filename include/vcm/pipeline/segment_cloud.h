// include/vcm/pipeline/segment_cloud.h — the whole `vcm segment` job in one call (paper §8):
// estimate() (pipeline/estimate.h), then the Rips (or k-nearest) graph, the geodesic distance g
// to the feature points (edge or corner) and persistence-based clustering of min(g, σ).
//
// In: a 3D cloud, the estimate options and PatchOptions, whose fields are named as the CLI's
// options (`vcm segment --help`); empty fields are derived as the CLI derives them. Out: the
// Estimates, the Segmentation (labels 0..K−1, g, the persistence diagram), the parameters used.
//
//   vcm::SegmentedCloud s = vcm::segment(points, vcm::EstimateOptions{}, vcm::PatchOptions{});
//   s.segmentation.labels[i], s.segmentation.cluster_count
#pragma once

#include "vcm/pipeline/estimate.h"
#include "vcm/segment/segment.h"

#include <optional>

namespace vcm {

/// Options of the segmentation step (the CLI's `vcm segment` options beyond the estimate ones).
struct PatchOptions {
  /// --rips-radius μ. Empty: r, at most the radius whose balls hold ~50 points.
  std::optional<double> rips_radius;
  /// --knn-graph K: the symmetric K-nearest-neighbour graph instead of the Rips graph.
  std::optional<int> knn_graph;
  /// --persistence τ. Empty: from the largest gap of the diagram.
  std::optional<double> persistence;
  /// --distance-cap σ (+inf: plain g, §8 as written). Empty: 5 r.
  std::optional<double> distance_cap;
  int min_size = 0;  //!< --min-size: merge segments of fewer points into a neighbour (0: off)
};

/// What segment() computed, one row per input point.
struct SegmentedCloud {
  Estimates estimates;        //!< estimate(points, estimate_options)
  Segmentation segmentation;  //!< labels, g, the diagram, τ used, the graph's size
  double rips_radius = 0.0;   //!< μ used (0 with the k-nearest graph)
  double distance_cap = 0.0;  //!< σ used
};

/// Runs `vcm segment`: estimate(), then §8 on the edge and corner points.
///
/// @throws std::invalid_argument with the CLI's message for a bad option (as estimate()), or
///         naming the patch option (μ ≤ 0, K < 1, τ < 0, σ not > 0, min_size < 0)
[[nodiscard]] SegmentedCloud segment(const Points& points, const EstimateOptions& estimate_options,
                                     const PatchOptions& patch_options = {});

/// The CLI's output columns of `vcm segment`: estimate_columns(), then geodesic_distance, label.
[[nodiscard]] std::vector<OutputColumn> segment_columns(const SegmentedCloud& segmented);

/// #P by segment_columns().size(), row i for points.row(i).
[[nodiscard]] Eigen::MatrixXd segment_table(const Points& points, const SegmentedCloud& segmented);

}  // namespace vcm
