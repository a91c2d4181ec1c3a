// include/vcm/segment/neighborhood_graph.h — the neighbourhood graphs of §8: the Rips graph of
// parameter μ ("an edge between any two points of C whose Euclidean distance is less than μ") and
// a symmetric k-nearest-neighbour graph, stored compactly (CSR).
//
// In: #P by 3 points and μ (or k), or any edge list. Out: a NeighborhoodGraph, undirected: every
// edge {i, j} is stored twice, as j in the list of i and i in the list of j, with the same length.
// The later stages (geodesic_distance.h, persistence_clustering.h) take any NeighborhoodGraph, so
// they can run on a graph built by other means (graph_from_edges).
#pragma once

#include "vcm/types.h"

#include <cstdint>
#include <vector>

namespace vcm {

/// An undirected weighted graph in compressed sparse row form. The neighbours of vertex v are
/// neighbors[offsets[v] .. offsets[v+1]), sorted by increasing index, without v itself and
/// without repetition; lengths[e] is the length of the edge neighbors[e] (>= 0 and finite).
struct NeighborhoodGraph {
  std::vector<std::int64_t> offsets{0};  //!< #V + 1, offsets[0] = 0, offsets[#V] = #E (directed)
  std::vector<std::int32_t> neighbors;   //!< #E: the other end of each half-edge
  std::vector<double> lengths;           //!< #E: its length (Euclidean for the point graphs)

  [[nodiscard]] std::int32_t vertex_count() const { return static_cast<std::int32_t>(offsets.size() - 1); }
  /// Number of stored half-edges (twice the number of undirected edges).
  [[nodiscard]] std::int64_t half_edge_count() const { return offsets.back(); }
  [[nodiscard]] std::int64_t degree(std::int32_t vertex) const { return offsets[vertex + 1] - offsets[vertex]; }
};

/// Options of rips_graph() and knn_graph().
struct NeighborhoodGraphOptions {
  int threads = 0;  //!< 0 = all cores; the graph is the same for every thread count
};

/// §8: the Rips graph of parameter μ: an edge {i, j}, i ≠ j, whenever |p_i − p_j| < μ (strict),
/// of length |p_i − p_j|. The distance is computed from p_i − p_j, whose norm equals that of
/// p_j − p_i bit for bit, so the graph is exactly symmetric and does not depend on the order of
/// the points (a permutation of the points permutes the graph). Points at identical positions are
/// joined by an edge of length 0. Queries run in parallel on the project's kd-tree, visiting the
/// points in Morton order for cache locality; each row is then stored at its vertex.
///
/// @param[in] points       #P by 3, finite, #P < 2³¹
/// @param[in] rips_radius  μ > 0, in the units of the points (not squared)
/// @return the graph on #P vertices, vertex i for points.row(i)
/// @throws std::invalid_argument naming rips_radius if μ <= 0 or not finite, or points if a
///         coordinate is not finite or there are too many of them
[[nodiscard]] NeighborhoodGraph rips_graph(const Points& points, double rips_radius,
                                           const NeighborhoodGraphOptions& options = {});

/// The symmetric k-nearest-neighbour graph: an edge {i, j} when j is among the k nearest other
/// points of i or i among those of j (the union, so every vertex has degree >= k when #P > k).
/// Points at identical positions are neighbours at length 0. Ties at the
/// k-th distance are broken by the kd-tree, so with exact ties the graph may depend on the order
/// of the points; with distinct distances it does not.
///
/// @param[in] points          #P by 3, finite
/// @param[in] neighbor_count  k >= 1
/// @throws std::invalid_argument naming neighbor_count if k < 1
[[nodiscard]] NeighborhoodGraph knn_graph(const Points& points, int neighbor_count,
                                          const NeighborhoodGraphOptions& options = {});

/// Any undirected graph from an edge list: row e of `edges` joins edges(e,0) and edges(e,1), of
/// length lengths[e]. An edge listed twice (in either direction) is kept once, with the smaller
/// length; a loop (i, i) is dropped.
///
/// @param[in] vertex_count  #V >= 0
/// @param[in] edges         #E by 2, indices in [0, #V)
/// @param[in] lengths       #E, each >= 0 and finite
/// @throws std::invalid_argument naming the argument on an index out of range, a size mismatch
///         or a length that is negative or not finite
[[nodiscard]] NeighborhoodGraph graph_from_edges(std::int32_t vertex_count, const Eigen::MatrixX2i& edges,
                                                 const Eigen::VectorXd& lengths);

}  // namespace vcm
