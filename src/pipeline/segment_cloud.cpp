// src/pipeline/segment_cloud.cpp — see include/vcm/pipeline/segment_cloud.h.
#include "vcm/pipeline/segment_cloud.h"

#include "pipeline/estimate_stages.h"
#include "pipeline/report.h"
#include "vcm/estimate/default_radii.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vcm {
namespace {

void check_patch_options(const PatchOptions& options) {
  using detail::number_text;
  if (options.rips_radius && !(*options.rips_radius > 0.0 && std::isfinite(*options.rips_radius)))
    throw std::invalid_argument("--rips-radius: must be a positive number, got " + number_text(*options.rips_radius));
  if (options.knn_graph && (*options.knn_graph < 1 || *options.knn_graph > 100000))
    throw std::invalid_argument("--knn-graph: Value " + std::to_string(*options.knn_graph) + " not in range 1 to 100000");
  if (options.knn_graph && options.rips_radius) throw std::invalid_argument("--knn-graph excludes --rips-radius");
  if (options.persistence && !(*options.persistence >= 0.0))
    throw std::invalid_argument("--persistence: must be >= 0, got " + number_text(*options.persistence));
  if (options.distance_cap && !(*options.distance_cap > 0.0))
    throw std::invalid_argument("--distance-cap: must be > 0 or inf, got " + number_text(*options.distance_cap));
  if (options.min_size < 0) throw std::invalid_argument("--min-size: must be >= 0, got " + std::to_string(options.min_size));
}

}  // namespace

SegmentedCloud segment(const Points& points, const EstimateOptions& estimate_options, const PatchOptions& patch_options) {
  check_patch_options(patch_options);
  if (estimate_options.normals_only) throw std::invalid_argument("segment: the segmentation needs the features, not --normals-only");
  SegmentedCloud result;
  result.estimates = estimate(points, estimate_options);
  const Estimates& estimates = result.estimates;
  const detail::Report report(estimate_options);

  // §8: the graph, g = distance to the feature points (edge or corner), ToMATo on g.
  SegmentOptions options{.distance_cap = patch_options.distance_cap.value_or(5.0 * estimates.convolution_radius),
                         .persistence_threshold = patch_options.persistence.value_or(std::numeric_limits<double>::quiet_NaN()),
                         .min_cluster_size = patch_options.min_size,
                         .threads = estimate_options.threads};
  if (patch_options.knn_graph) {
    options.graph = GraphKind::Knn;
    options.neighbor_count = *patch_options.knn_graph;
    report.say("graph: symmetric %d-nearest-neighbour graph", options.neighbor_count);
  } else {
    // Default μ: r, but no more than the radius whose balls hold ~50 points (a large r would make
    // the graph huge: 1M points with r holding ~3000 points would be 3·10⁹ edges).
    const char* derivation = "";
    options.rips_radius = patch_options.rips_radius.value_or(0.0);
    if (!patch_options.rips_radius) {
      const double fifty_points = suggest_radii(points).convolution_radius;
      options.rips_radius = std::min(estimates.convolution_radius, fifty_points);
      derivation = options.rips_radius < estimates.convolution_radius ? " (derived: B(p,mu) holds ~50 points, < r)"
                                                                      : " (derived: the convolution radius r)";
    }
    report.say("graph: Rips graph, mu = %.6g%s", options.rips_radius, derivation);
  }
  report.say("clustering min(g, sigma), sigma = %.6g%s", options.distance_cap,
             patch_options.distance_cap ? "" : " (derived: 5 r)");
  result.rips_radius = options.rips_radius;
  result.distance_cap = options.distance_cap;
  const Eigen::VectorXi feature_flags = (estimates.edge.array() != 0 || estimates.corner.array() != 0).cast<int>();
  const double start = report.seconds();
  result.segmentation = segment(points, feature_flags, options);
  report.say("segmentation done (%.2f s): %lld edges, %lld peaks, %lld feature points", report.seconds() - start,
             static_cast<long long>(result.segmentation.edge_count),
             static_cast<long long>(result.segmentation.diagram.peaks.size()), static_cast<long long>(feature_flags.sum()));
  return result;
}

std::vector<OutputColumn> segment_columns(const SegmentedCloud& segmented) {
  std::vector<OutputColumn> columns = estimate_columns(segmented.estimates);
  columns.push_back({"geodesic_distance"});
  columns.push_back({"label", true});
  return columns;
}

Eigen::MatrixXd segment_table(const Points& points, const SegmentedCloud& segmented) {
  const Eigen::MatrixXd estimates = estimate_table(points, segmented.estimates);
  Eigen::MatrixXd table(points.rows(), estimates.cols() + 2);
  table.leftCols(estimates.cols()) = estimates;
  table.col(estimates.cols()) = segmented.segmentation.geodesic_distances;
  table.col(estimates.cols() + 1) = segmented.segmentation.labels.cast<double>();
  return table;
}

}  // namespace vcm
