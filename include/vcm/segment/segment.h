// include/vcm/segment/segment.h — §8 end to end on a cloud whose features are known: neighbourhood
// graph → geodesic distance g to the features → persistence-based clustering of g.
//
// In: #P by 3 points, #P feature flags (from features(): edge or corner) and SegmentOptions.
// Out: a Segmentation: g, a label 0..K−1 per point (input order), the persistence diagram and τ.
// Each stage is a function of its own (neighborhood_graph.h, geodesic_distance.h,
// persistence_clustering.h); this header only chains them.
#pragma once

#include "vcm/estimate/features.h"
#include "vcm/segment/neighborhood_graph.h"
#include "vcm/segment/persistence_clustering.h"
#include "vcm/types.h"

#include <cstdint>
#include <limits>

namespace vcm {

/// Which neighbourhood graph segment() builds.
enum class GraphKind {
  Rips,  //!< §8: edges shorter than SegmentOptions::rips_radius (μ)
  Knn,   //!< symmetric k-nearest-neighbour graph, k = SegmentOptions::neighbor_count
};

/// Options of segment(); the defaults live here and nowhere else.
struct SegmentOptions {
  GraphKind graph = GraphKind::Rips;
  /// μ of §8 (> 0, required for GraphKind::Rips). The CLI's default is r, the convolution
  /// radius, capped at the radius whose balls hold ~50 points (suggest_radii) so that the graph
  /// stays small when r is large: B(p, μ) then holds tens of points, so no point is left without
  /// a neighbour (with μ = r/2,
  /// ~12 neighbours, a 16k-point sample already had an isolated point, a segment of its own).
  /// An edge may cross a feature band (about r wide) near its edge, which only lifts the death
  /// of a patch from 0 to a small fraction of r.
  double rips_radius = 0.0;
  int neighbor_count = 10;  //!< k of GraphKind::Knn
  /// σ (> 0): ToMATo clusters min(g, σ) instead of g. +inf (the default) is §8 as written.
  /// Why cap: two patches fully separated by features meet at a saddle of g near 0, two parts of
  /// one patch that a crease only partly separates meet at a saddle higher than σ wherever the
  /// crease has a feature-free gap wider than about 2σ, so they merge (prominence 0 once capped);
  /// and the prominence of a patch, min(peak, σ) − saddle, no longer grows with the patch's size,
  /// so the largest gap of the diagram separates the patches from the noise instead of the big
  /// patches from the small ones (docs/experiments.md, "Segmentation"). The CLI's default is 5r.
  double distance_cap = std::numeric_limits<double>::infinity();
  /// τ; NaN = choose_persistence_threshold (the largest gap of the diagram)
  double persistence_threshold = std::numeric_limits<double>::quiet_NaN();
  int min_cluster_size = 0;  //!< PersistenceClusteringOptions::min_cluster_size
  int threads = 0;           //!< graph construction; 0 = all cores; results do not depend on it
};

/// What segment() computed, one row per point.
struct Segmentation {
  Eigen::VectorXd geodesic_distances;  //!< #P: g(p), +inf on components without a feature (never capped)
  Eigen::VectorXi labels;              //!< #P: 0..K−1, canonical (see persistence_clustering)
  int cluster_count = 0;               //!< K
  double persistence_threshold = 0.0;  //!< τ used
  PersistenceDiagram diagram;          //!< every peak of min(g, distance_cap), before merging
  std::int64_t edge_count = 0;         //!< undirected edges of the graph
};

/// The sources of §8's g: the points flagged as a sharp edge or a corner.
[[nodiscard]] Eigen::VectorXi feature_points(const Features& features);

/// §8: builds the graph, g = geodesic_distance(graph, feature_flags), and clusters g (or
/// min(g, distance_cap)) with persistence_clustering(graph, g, decreasing_order(g, &points), ...):
/// ties of g (the feature
/// points all have g = 0; +inf without features) are broken by position, so the labels do not
/// depend on the order of the points (a permutation of the input permutes the labels) nor on
/// the thread count.
///
/// @param[in] points         #P by 3
/// @param[in] feature_flags  #P, nonzero on feature points (feature_points(features(...)))
/// @param[in] options        graph, distance cap, τ, minimum size, threads
/// @throws std::invalid_argument naming the option or argument (sizes, μ <= 0, k < 1, τ < 0,
///         distance_cap not > 0)
[[nodiscard]] Segmentation segment(const Points& points, const Eigen::VectorXi& feature_flags,
                                   const SegmentOptions& options);

}  // namespace vcm
