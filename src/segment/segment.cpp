// src/segment/segment.cpp — §8: graph → g → ToMATo on g.
#include "vcm/segment/segment.h"

#include "vcm/segment/geodesic_distance.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm {

Eigen::VectorXi feature_points(const Features& features) {
  return (features.edge.array() != 0 || features.corner.array() != 0).cast<int>();
}

Segmentation segment(const Points& points, const Eigen::VectorXi& feature_flags, const SegmentOptions& options) {
  if (feature_flags.size() != points.rows())
    throw std::invalid_argument("feature_flags: " + std::to_string(feature_flags.size()) + " flags for " +
                                std::to_string(points.rows()) + " points");
  if (!(options.distance_cap > 0.0))
    throw std::invalid_argument("distance_cap must be > 0 (+inf: no cap), got " + std::to_string(options.distance_cap));
  const NeighborhoodGraph graph = options.graph == GraphKind::Rips
                                      ? rips_graph(points, options.rips_radius, {.threads = options.threads})
                                      : knn_graph(points, options.neighbor_count, {.threads = options.threads});
  Segmentation result;
  result.edge_count = graph.half_edge_count() / 2;
  result.geodesic_distances = geodesic_distance(graph, feature_flags);  // §8: g(p)
  // §8 seeks the minima of f = −g: here the maxima of g, the density of ToMATo, capped at σ
  // (SegmentOptions::distance_cap says why).
  const Eigen::VectorXd density = result.geodesic_distances.cwiseMin(options.distance_cap);
  const PersistenceClustering clustering =
      persistence_clustering(graph, density, decreasing_order(density, &points),
                             {.persistence_threshold = options.persistence_threshold,
                              .min_cluster_size = options.min_cluster_size});
  result.labels = clustering.labels;
  result.cluster_count = clustering.cluster_count;
  result.persistence_threshold = clustering.persistence_threshold;
  result.diagram = clustering.diagram;
  return result;
}

}  // namespace vcm
