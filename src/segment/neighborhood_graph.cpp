// src/segment/neighborhood_graph.cpp — Rips and k-nearest-neighbour graphs in CSR form (§8).
#include "vcm/segment/neighborhood_graph.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "spatial/spatial_order.h"
#include "vcm/spatial/kd_tree.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace vcm {
namespace {

// The length of the edge {i, j}: the same bits for (i, j) and (j, i), since p_i − p_j = −(p_j − p_i)
// exactly and the squares and their sum are then computed identically.
double edge_length(const Points& points, Eigen::Index i, Eigen::Index j) {
  const double dx = points(i, 0) - points(j, 0), dy = points(i, 1) - points(j, 1), dz = points(i, 2) - points(j, 2);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void check_vertex_count(Eigen::Index count, const char* name) {
  if (count >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument(std::string(name) + ": " + std::to_string(count) + " vertices, at most 2^31 - 2 are supported");
}

// One half-edge before compression: source, target, length.
struct HalfEdge {
  std::int32_t source;
  std::int32_t target;
  double length;
};

// CSR from half-edges in any order: sorted by (source, target, length), one per (source, target)
// (the shortest), loops dropped.
NeighborhoodGraph compress(std::int32_t vertex_count, std::vector<HalfEdge>& half_edges) {
  tbb::parallel_sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& a, const HalfEdge& b) {
    return std::tie(a.source, a.target, a.length) < std::tie(b.source, b.target, b.length);
  });
  NeighborhoodGraph graph;
  graph.offsets.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  graph.neighbors.reserve(half_edges.size());
  graph.lengths.reserve(half_edges.size());
  for (std::size_t e = 0; e < half_edges.size(); ++e) {
    const HalfEdge& h = half_edges[e];
    if (h.source == h.target) continue;
    if (e > 0 && half_edges[e - 1].source == h.source && half_edges[e - 1].target == h.target) continue;
    graph.neighbors.push_back(h.target);
    graph.lengths.push_back(h.length);
    ++graph.offsets[static_cast<std::size_t>(h.source) + 1];
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(vertex_count); ++v) graph.offsets[v + 1] += graph.offsets[v];
  return graph;
}

}  // namespace

NeighborhoodGraph rips_graph(const Points& points, double rips_radius, const NeighborhoodGraphOptions& options) {
  detail::validate_positive(rips_radius, "rips_radius");
  detail::check_threads(options.threads);
  detail::validate_points(points, 0);
  check_vertex_count(points.rows(), "points");
  const KdTree tree(points);
  // Vertices are queried in Morton order (spatial_order.h: consecutive queries share tree nodes
  // and neighbours in cache; 1M shuffled icosahedron samples, one thread: 9.2 s CPU against
  // 17.7 s in input order), in blocks of that order, each filled by one task; rows are then
  // copied to their vertex's place. Every row is sorted by neighbour index, so the graph is the
  // same for every thread count and point order.
  const std::size_t count = static_cast<std::size_t>(points.rows());
  const std::vector<std::uint32_t> visit = detail::spatial_order(points);
  constexpr std::size_t kBlock = 128;  // for_each_index groups >= 128 blocks per task
  const std::size_t block_count = (count + kBlock - 1) / kBlock;
  struct Block {
    std::vector<std::int64_t> starts;  // row k of the block: [starts[k], starts[k+1]) of the arrays below
    std::vector<std::int32_t> neighbors;
    std::vector<double> lengths;
  };
  std::vector<Block> blocks(block_count);
  // The kd-tree's test is its own; ask for a little more and decide |p_i − p_j| < μ here, on the
  // symmetric edge_length.
  const double query_radius = rips_radius * (1.0 + 1e-9);
  NeighborhoodGraph graph;
  graph.offsets.assign(count + 1, 0);
  detail::for_each_index(block_count, options.threads, nullptr, [&](std::size_t b) {
    Block& block = blocks[b];
    std::vector<Neighbor> found;
    std::vector<std::pair<std::int32_t, double>> row;
    const std::size_t end = std::min(count, (b + 1) * kBlock);
    block.starts.push_back(0);
    for (std::size_t k = b * kBlock; k < end; ++k) {
      const auto i = static_cast<Eigen::Index>(visit[k]);
      tree.within_radius(points.row(i).transpose(), query_radius, found);
      row.clear();
      for (const Neighbor& neighbor : found) {
        if (neighbor.index == i) continue;
        const double length = edge_length(points, i, neighbor.index);
        if (length < rips_radius) row.emplace_back(static_cast<std::int32_t>(neighbor.index), length);  // §8: closer than μ
      }
      std::sort(row.begin(), row.end());
      for (const auto& [neighbor, length] : row) {
        block.neighbors.push_back(neighbor);
        block.lengths.push_back(length);
      }
      block.starts.push_back(static_cast<std::int64_t>(block.neighbors.size()));
      graph.offsets[static_cast<std::size_t>(i) + 1] = static_cast<std::int64_t>(row.size());  // degree for now
    }
  });
  for (std::size_t v = 0; v < count; ++v) graph.offsets[v + 1] += graph.offsets[v];
  graph.neighbors.resize(static_cast<std::size_t>(graph.offsets[count]));
  graph.lengths.resize(graph.neighbors.size());
  detail::for_each_index(block_count, options.threads, nullptr, [&](std::size_t b) {
    Block& block = blocks[b];
    for (std::size_t k = b * kBlock, row = 0; row + 1 < block.starts.size(); ++k, ++row) {
      const std::int64_t target = graph.offsets[visit[k]];
      std::copy(block.neighbors.begin() + block.starts[row], block.neighbors.begin() + block.starts[row + 1],
                graph.neighbors.begin() + target);
      std::copy(block.lengths.begin() + block.starts[row], block.lengths.begin() + block.starts[row + 1],
                graph.lengths.begin() + target);
    }
    block = Block{};  // release as we go: the blocks hold a second copy of the graph
  });
  return graph;
}

NeighborhoodGraph knn_graph(const Points& points, int neighbor_count, const NeighborhoodGraphOptions& options) {
  if (neighbor_count < 1) throw std::invalid_argument("neighbor_count must be >= 1, got " + std::to_string(neighbor_count));
  detail::check_threads(options.threads);
  detail::validate_points(points, 0);
  check_vertex_count(points.rows(), "points");
  const std::size_t count = static_cast<std::size_t>(points.rows());
  const std::size_t k = static_cast<std::size_t>(std::min<Eigen::Index>(neighbor_count, std::max<Eigen::Index>(points.rows() - 1, 0)));
  const KdTree tree(points);
  // Slot 2(k·i + s) holds i → j, slot 2(k·i + s) + 1 holds j → i; unused slots are loops.
  std::vector<HalfEdge> half_edges(2 * k * count);
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t v) {
    const Eigen::Index i = static_cast<Eigen::Index>(v);
    thread_local std::vector<Neighbor> found;
    tree.nearest(points.row(i).transpose(), static_cast<int>(k) + 1, found);
    std::size_t s = 0;
    for (const Neighbor& neighbor : found) {
      if (neighbor.index == i || s == k) continue;
      const double length = edge_length(points, i, neighbor.index);
      const auto j = static_cast<std::int32_t>(neighbor.index);
      half_edges[2 * (k * v + s)] = {static_cast<std::int32_t>(v), j, length};
      half_edges[2 * (k * v + s) + 1] = {j, static_cast<std::int32_t>(v), length};
      ++s;
    }
    for (; s < k; ++s) {
      half_edges[2 * (k * v + s)] = {static_cast<std::int32_t>(v), static_cast<std::int32_t>(v), 0.0};
      half_edges[2 * (k * v + s) + 1] = {static_cast<std::int32_t>(v), static_cast<std::int32_t>(v), 0.0};
    }
  });
  return compress(static_cast<std::int32_t>(count), half_edges);
}

NeighborhoodGraph graph_from_edges(std::int32_t vertex_count, const Eigen::MatrixX2i& edges, const Eigen::VectorXd& lengths) {
  if (vertex_count < 0) throw std::invalid_argument("vertex_count must be >= 0, got " + std::to_string(vertex_count));
  if (lengths.size() != edges.rows())
    throw std::invalid_argument("lengths: " + std::to_string(lengths.size()) + " values for " + std::to_string(edges.rows()) + " edges");
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(2 * static_cast<std::size_t>(edges.rows()));
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    const int a = edges(e, 0), b = edges(e, 1);
    if (a < 0 || a >= vertex_count || b < 0 || b >= vertex_count)
      throw std::invalid_argument("edges: row " + std::to_string(e) + " (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") has an index outside [0, " + std::to_string(vertex_count) + ")");
    if (!(lengths[e] >= 0.0) || !std::isfinite(lengths[e]))
      throw std::invalid_argument("lengths: entry " + std::to_string(e) + " is " + std::to_string(lengths[e]) +
                                  ", lengths must be >= 0 and finite");
    half_edges.push_back({a, b, lengths[e]});
    half_edges.push_back({b, a, lengths[e]});
  }
  return compress(vertex_count, half_edges);
}

}  // namespace vcm
