// src/segment/geodesic_distance.cpp — multi-source Dijkstra on a CSR graph (§8, g(p)).
#include "vcm/segment/geodesic_distance.h"

#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vcm {

Eigen::VectorXd geodesic_distance(const NeighborhoodGraph& graph, const Eigen::VectorXi& sources) {
  const std::int32_t vertex_count = graph.vertex_count();
  if (sources.size() != vertex_count)
    throw std::invalid_argument("sources: " + std::to_string(sources.size()) + " flags for a graph of " +
                                std::to_string(vertex_count) + " vertices");
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(vertex_count, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::int32_t>;  // (tentative distance, vertex), smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::int32_t v = 0; v < vertex_count; ++v)
    if (sources[v] != 0) {
      distance[v] = 0.0;
      heap.emplace(0.0, v);
    }
  // Lazy deletion: an entry whose distance is above the vertex's current one is stale.
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > distance[u]) continue;
    for (std::int64_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      const std::int32_t v = graph.neighbors[e];
      const double through_u = d + graph.lengths[e];
      if (through_u < distance[v]) {
        distance[v] = through_u;
        heap.emplace(through_u, v);
      }
    }
  }
  return distance;
}

}  // namespace vcm
