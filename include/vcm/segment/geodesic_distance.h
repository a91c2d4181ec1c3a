// include/vcm/segment/geodesic_distance.h — graph distance to a set of source vertices (§8: g(p),
// "the geodesic distance in the Rips graph from p to the closest feature point").
//
// In: any NeighborhoodGraph and per-vertex source flags (the feature points). Out: per vertex, the
// length of a shortest path to the nearest source (multi-source Dijkstra), +inf where no source
// can be reached. The segmentation clusters g with persistence_clustering(); the paper writes it
// as the minima of f = −g.
#pragma once

#include "vcm/segment/neighborhood_graph.h"

#include <Eigen/Core>

namespace vcm {

/// g(v) = min over sources s and paths v ~> s of the sum of the edge lengths (0 at a source).
///
/// Multi-source Dijkstra with a binary heap, O(#E + #V log #V). The result is the unique solution
/// of g(v) = min(0 if v is a source, min over neighbours u of g(u) + length(u, v)) in floating
/// point, so it does not depend on the order in which vertices are settled: permuting the
/// vertices permutes g, bit for bit.
///
/// @param[in] graph    any NeighborhoodGraph (lengths >= 0)
/// @param[in] sources  #V flags, nonzero for a source (e.g. Features::edge, or edge | corner)
/// @return #V distances; every entry +inf when there is no source, and on the connected
///         components that hold none
/// @throws std::invalid_argument naming sources if its size is not #V
[[nodiscard]] Eigen::VectorXd geodesic_distance(const NeighborhoodGraph& graph, const Eigen::VectorXi& sources);

}  // namespace vcm
