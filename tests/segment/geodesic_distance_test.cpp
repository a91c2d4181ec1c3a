// tests/segment/geodesic_distance_test.cpp — multi-source Dijkstra against Floyd–Warshall, on
// unreachable parts, and under a permutation of the vertices.
#include "vcm/segment/geodesic_distance.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace vcm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// All-pairs shortest paths by Floyd–Warshall, then the minimum over the sources.
Eigen::VectorXd floyd_warshall_to_sources(const NeighborhoodGraph& graph, const Eigen::VectorXi& sources) {
  const int n = graph.vertex_count();
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, n, kInf);
  for (int v = 0; v < n; ++v) {
    d(v, v) = 0.0;
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
      d(v, graph.neighbors[e]) = std::min(d(v, graph.neighbors[e]), graph.lengths[e]);
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d(i, j) = std::min(d(i, j), d(i, k) + d(k, j));
  Eigen::VectorXd result = Eigen::VectorXd::Constant(n, kInf);
  for (int v = 0; v < n; ++v)
    for (int s = 0; s < n; ++s)
      if (sources[s]) result[v] = std::min(result[v], d(v, s));
  return result;
}

// A random graph with random lengths: edges of a Rips graph on random points (several
// components at this radius), lengths unrelated to the positions.
NeighborhoodGraph random_graph(int count, double mu, unsigned seed) {
  const Points points = testing::cube_volume_points(count, 1.0, seed);
  const NeighborhoodGraph rips = rips_graph(points, mu);
  std::mt19937 generator(seed + 1);
  std::uniform_real_distribution<double> length(0.01, 1.0);
  std::vector<Eigen::Vector2i> pairs;
  for (int v = 0; v < rips.vertex_count(); ++v)
    for (std::int64_t e = rips.offsets[v]; e < rips.offsets[v + 1]; ++e)
      if (v < rips.neighbors[e]) pairs.emplace_back(v, rips.neighbors[e]);
  Eigen::MatrixX2i edges(static_cast<Eigen::Index>(pairs.size()), 2);
  Eigen::VectorXd lengths(edges.rows());
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    edges.row(e) = pairs[static_cast<std::size_t>(e)].transpose();
    lengths[e] = length(generator);
  }
  return graph_from_edges(count, edges, lengths);
}

TEST(SegmentGeodesicDistance, EqualsFloydWarshall) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const NeighborhoodGraph graph = random_graph(250, 0.35, seed);
    std::mt19937 generator(seed);
    Eigen::VectorXi sources = Eigen::VectorXi::Zero(graph.vertex_count());
    for (int s = 0; s < 1 + static_cast<int>(seed) * 3; ++s) sources[std::uniform_int_distribution<int>(0, 249)(generator)] = 1;
    const Eigen::VectorXd g = geodesic_distance(graph, sources);
    const Eigen::VectorXd expected = floyd_warshall_to_sources(graph, sources);
    int unreachable = 0;
    for (int v = 0; v < graph.vertex_count(); ++v) {
      if (std::isinf(expected[v])) {
        EXPECT_TRUE(std::isinf(g[v]) && g[v] > 0) << v;
        ++unreachable;
      } else {
        EXPECT_NEAR(g[v], expected[v], 1e-12 * (1.0 + expected[v])) << v;  // summation order only
      }
      if (sources[v]) EXPECT_EQ(g[v], 0.0);
    }
    RecordProperty("unreachable", unreachable);
  }
}

TEST(SegmentGeodesicDistance, NoSourceOrNoEdgeGivesInfinity) {
  const NeighborhoodGraph graph = random_graph(50, 0.5, 4);
  const Eigen::VectorXd none = geodesic_distance(graph, Eigen::VectorXi::Zero(50));
  EXPECT_TRUE((none.array() == kInf).all());
  // Two vertices, no edge: the source gets 0, the other +inf.
  const NeighborhoodGraph isolated = graph_from_edges(2, Eigen::MatrixX2i(0, 2), Eigen::VectorXd(0));
  const Eigen::VectorXd g = geodesic_distance(isolated, Eigen::Vector2i(1, 0));
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], kInf);
  EXPECT_THROW((void)geodesic_distance(graph, Eigen::VectorXi::Zero(49)), std::invalid_argument);
}

// A path 0 - 1 - 2 - 3 - 4 with sources at both ends: the distance to the nearer one.
TEST(SegmentGeodesicDistance, PathByHand) {
  Eigen::MatrixX2i edges(4, 2);
  edges << 0, 1, 1, 2, 2, 3, 3, 4;
  const NeighborhoodGraph graph = graph_from_edges(5, edges, Eigen::Vector4d(1.0, 2.0, 4.0, 0.5));
  Eigen::VectorXi sources = Eigen::VectorXi::Zero(5);
  sources[0] = sources[4] = 1;
  Eigen::VectorXd expected(5);
  expected << 0.0, 1.0, 3.0, 0.5, 0.0;
  EXPECT_EQ(geodesic_distance(graph, sources), expected);
}

// Relabelling the vertices relabels g, bit for bit.
TEST(SegmentGeodesicDistance, PermutationInvariant) {
  const Points points = testing::sphere_points(5000, 1.0, 9);
  const NeighborhoodGraph graph = rips_graph(points, 0.1);
  Eigen::VectorXi sources = (points.col(2).array().abs() < 0.02).cast<int>();
  const Eigen::VectorXd g = geodesic_distance(graph, sources);
  std::vector<int> permutation(points.rows());
  std::iota(permutation.begin(), permutation.end(), 0);
  std::shuffle(permutation.begin(), permutation.end(), std::mt19937(2));
  Points permuted(points.rows(), 3);
  Eigen::VectorXi permuted_sources(points.rows());
  for (int k = 0; k < points.rows(); ++k) {
    permuted.row(k) = points.row(permutation[k]);
    permuted_sources[k] = sources[permutation[k]];
  }
  const Eigen::VectorXd permuted_g = geodesic_distance(rips_graph(permuted, 0.1), permuted_sources);
  for (int k = 0; k < points.rows(); ++k) ASSERT_EQ(permuted_g[k], g[permutation[k]]) << k;
  // and g is within the graph-versus-surface bounds: at least the Euclidean distance to the band
  for (int v = 0; v < points.rows(); ++v)
    if (!sources[v]) EXPECT_GE(g[v], std::abs(points(v, 2)) - 0.02 - 1e-12);
}

}  // namespace
}  // namespace vcm
