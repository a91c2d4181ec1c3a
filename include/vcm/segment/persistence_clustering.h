// include/vcm/segment/persistence_clustering.h — persistence-based clustering (ToMATo) of a scalar
// function on a graph, the clustering of §8 [Chazal et al. 2013].
//
// In: any NeighborhoodGraph, one value per vertex (a "density": clusters grow from its maxima) and
// a persistence threshold τ (or none: chosen from the diagram). Out: a label 0..K−1 per vertex,
// the persistence diagram (birth, death of every peak) and the τ used.
//
// [Chazal et al. 2013] F. Chazal, L. J. Guibas, S. Y. Oudot, P. Skraba, "Persistence-Based
// Clustering in Riemannian Manifolds", Journal of the ACM 60(6), 2013 (the paper's [34]).
// §8 clusters the minima of f = −g, g the geodesic distance to the features; here the density is
// g itself and clusters grow from its maxima, the convention of Gudhi's gudhi.clustering.Tomato,
// whose partition this one reproduces (scripts/compare_tomato_gudhi.sh).
#pragma once

#include "vcm/segment/neighborhood_graph.h"
#include "vcm/types.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace vcm {

/// The processing order of persistence_clustering(): vertices by decreasing density; equal
/// densities by increasing position (x, then y, then z) when positions are given, then by index.
/// With positions, the order (hence the clustering) does not depend on the order of the points
/// except among points at identical positions with equal densities.
///
/// @param[in] density    #V values, none NaN (+inf allowed)
/// @param[in] positions  nullptr, or #V by 3 positions used to break ties
/// @return #V vertex indices, order[0] the highest
/// @throws std::invalid_argument naming density if a value is NaN, positions if its size differs
[[nodiscard]] std::vector<std::int32_t> decreasing_order(const Eigen::VectorXd& density, const Points* positions = nullptr);

/// The persistence diagram: one row per peak (a vertex processed before all its neighbours, the
/// root of a raw cluster), in order of birth (the processing order of the peaks).
struct PersistenceDiagram {
  Eigen::VectorXi peaks;   //!< #N: the peak vertex
  Eigen::VectorXd births;  //!< #N: density at the peak
  /// #N: density at the vertex where the peak's cluster met an older one (elder rule); −inf for
  /// the oldest peak of each connected component (it never dies)
  Eigen::VectorXd deaths;
  /// #N: births − deaths (0 when they are equal, including ∞ − ∞); +inf for the essential peaks
  [[nodiscard]] Eigen::VectorXd prominences() const;
};

/// Options of persistence_clustering(); the defaults live here and nowhere else.
struct PersistenceClusteringOptions {
  /// τ >= 0: a peak keeps its own cluster when its prominence exceeds τ (> τ, as Gudhi's Tomato
  /// counts them); the others are merged. NaN = choose_persistence_threshold(diagram).
  double persistence_threshold = std::numeric_limits<double>::quiet_NaN();
  /// After the τ merges, a cluster of fewer vertices than this is merged into the neighbouring
  /// cluster it shares the most edges with (smallest first; ties: the older cluster); a cluster
  /// without neighbours stays. 0 or 1 = none.
  int min_cluster_size = 0;
};

/// The result of persistence_clustering().
struct PersistenceClustering {
  /// #V labels 0..K−1. Clusters are numbered by the processing order of their oldest peak
  /// (decreasing birth, ties as in decreasing_order), so the numbering is canonical: the same
  /// for any thread count and, with decreasing_order(density, &positions), any point order.
  Eigen::VectorXi labels;
  int cluster_count = 0;               //!< K
  double persistence_threshold = 0.0;  //!< τ used (given or chosen)
  PersistenceDiagram diagram;          //!< every peak, before any merge
  Eigen::VectorXi leaf_labels;         //!< #V: the diagram row of the raw cluster of each vertex
};

/// ToMATo [Chazal et al. 2013], in the hierarchical form of Gudhi's implementation:
/// 1. Vertices are processed in `order`. A vertex none of whose neighbours is processed yet is a
///    peak and starts a raw cluster; any other joins the raw cluster of its highest processed
///    neighbour (the first in `order`): a discrete gradient ascent.
/// 2. Every other cluster (union-find root) met among the processed neighbours is merged with
///    the vertex's cluster (elder rule: the younger peak dies at the current density, a diagram
///    point (birth, death)), and the merge is recorded between the two raw clusters
///    met (that of the highest neighbour, and that of the first neighbour in `order` in the other
///    cluster), with its prominence birth − death. Clusters met at one vertex are visited by
///    increasing union-find root; roots follow union by rank as in boost::disjoint_sets, so the
///    merges are exactly Gudhi's.
/// 3. The partition is that of the raw clusters joined by the recorded merges of prominence <= τ.
///    A peak of prominence > τ thus keeps its cluster; so does each connected component's oldest.
/// 4. Optional: small clusters are merged away (PersistenceClusteringOptions::min_cluster_size).
/// Processing neighbours in `order` rather than in adjacency order makes the result depend on the
/// graph and the order only, not on how the vertices are numbered.
///
/// @param[in] graph    any NeighborhoodGraph (lengths are not used)
/// @param[in] density  #V values, none NaN; for §8, g = geodesic_distance(...)
/// @param[in] order    #V distinct vertices, by non-increasing density: decreasing_order(density)
///                     (ties by index) or decreasing_order(density, &positions)
/// @param[in] options  τ and the minimum cluster size
/// @throws std::invalid_argument naming the argument on a size mismatch, a NaN density, an
///         order that is not a permutation or not non-increasing, a negative τ or min size
[[nodiscard]] PersistenceClustering persistence_clustering(const NeighborhoodGraph& graph, const Eigen::VectorXd& density,
                                                           const std::vector<std::int32_t>& order,
                                                           const PersistenceClusteringOptions& options = {});

/// τ from the largest gap in the diagram: the finite positive prominences sorted decreasingly,
/// p1 >= p2 >= ... >= pm, followed by 0; τ is the midpoint of the widest interval
/// (p_{k+1}, p_k) (the first such k on equal widths), so the clusters kept are those of the
/// k peaks above the gap plus one per connected component. τ = 0 when no prominence is finite
/// and positive (only the essential clusters and ties remain).
[[nodiscard]] double choose_persistence_threshold(const PersistenceDiagram& diagram);

}  // namespace vcm
