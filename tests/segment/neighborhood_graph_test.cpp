// tests/segment/neighborhood_graph_test.cpp — Rips and kNN graphs against all pairs, the CSR
// invariants, thread counts and point order; graph_from_edges on hand-made lists.
#include "vcm/segment/neighborhood_graph.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace vcm {
namespace {

using EdgeSet = std::set<std::pair<int, int>>;

// Every stored half-edge, and the CSR invariants: sorted, no loop, no repetition, symmetric with
// the same length both ways.
EdgeSet half_edges(const NeighborhoodGraph& graph) {
  EdgeSet edges;
  EXPECT_EQ(graph.offsets.front(), 0);
  EXPECT_EQ(graph.neighbors.size(), graph.lengths.size());
  EXPECT_EQ(static_cast<std::int64_t>(graph.neighbors.size()), graph.half_edge_count());
  for (int v = 0; v < graph.vertex_count(); ++v)
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = graph.neighbors[e];
      EXPECT_NE(u, v);
      if (e > graph.offsets[v]) EXPECT_LT(graph.neighbors[e - 1], u);
      edges.emplace(v, u);
      // the reverse half-edge carries the same length, bit for bit
      const auto begin = graph.neighbors.begin() + graph.offsets[u], end = graph.neighbors.begin() + graph.offsets[u + 1];
      const auto back = std::lower_bound(begin, end, v);
      EXPECT_TRUE(back != end && *back == v);
      if (back != end && *back == v) EXPECT_EQ(graph.lengths[back - graph.neighbors.begin()], graph.lengths[e]);
    }
  return edges;
}

Points random_points(int count, unsigned seed) { return testing::cube_volume_points(count, 1.0, seed); }

TEST(SegmentNeighborhoodGraph, RipsEqualsAllPairs) {
  const Points points = random_points(1500, 7);
  for (const double mu : {0.05, 0.2, 0.45}) {
    SCOPED_TRACE(mu);
    const NeighborhoodGraph graph = rips_graph(points, mu);
    EdgeSet expected;
    for (int i = 0; i < points.rows(); ++i)
      for (int j = 0; j < points.rows(); ++j)
        if (i != j && (points.row(i) - points.row(j)).norm() < mu) expected.emplace(i, j);
    EXPECT_EQ(half_edges(graph), expected);
    for (int v = 0; v < graph.vertex_count(); ++v)
      for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
        EXPECT_NEAR(graph.lengths[e], (points.row(v) - points.row(graph.neighbors[e])).norm(), 1e-15);
  }
}

TEST(SegmentNeighborhoodGraph, RipsSameForAnyThreadCountAndPointOrder) {
  const Points points = random_points(20000, 11);
  const NeighborhoodGraph one = rips_graph(points, 0.08, {.threads = 1});
  const NeighborhoodGraph many = rips_graph(points, 0.08, {.threads = 4});
  EXPECT_EQ(one.offsets, many.offsets);
  EXPECT_EQ(one.neighbors, many.neighbors);
  EXPECT_EQ(one.lengths, many.lengths);
  // permuted[k] = points[permutation[k]]: edge {a, b} of the permuted cloud is {perm[a], perm[b]}.
  std::vector<int> permutation(points.rows());
  std::iota(permutation.begin(), permutation.end(), 0);
  std::shuffle(permutation.begin(), permutation.end(), std::mt19937(5));
  Points permuted(points.rows(), 3);
  for (int k = 0; k < points.rows(); ++k) permuted.row(k) = points.row(permutation[k]);
  const NeighborhoodGraph shuffled = rips_graph(permuted, 0.08);
  ASSERT_EQ(shuffled.half_edge_count(), one.half_edge_count());
  for (int a = 0; a < shuffled.vertex_count(); ++a) {
    const int i = permutation[a];
    ASSERT_EQ(shuffled.degree(a), one.degree(i));
    for (std::int64_t e = shuffled.offsets[a]; e < shuffled.offsets[a + 1]; ++e) {
      const int j = permutation[shuffled.neighbors[e]];
      const auto begin = one.neighbors.begin() + one.offsets[i], end = one.neighbors.begin() + one.offsets[i + 1];
      const auto found = std::lower_bound(begin, end, j);
      ASSERT_TRUE(found != end && *found == j);
      EXPECT_EQ(one.lengths[found - one.neighbors.begin()], shuffled.lengths[e]);
    }
  }
}

TEST(SegmentNeighborhoodGraph, KnnIsSymmetrisedBruteForce) {
  const Points points = random_points(800, 13);
  for (const int k : {1, 4, 10}) {
    SCOPED_TRACE(k);
    EdgeSet expected;
    for (int i = 0; i < points.rows(); ++i) {
      std::vector<std::pair<double, int>> by_distance;
      for (int j = 0; j < points.rows(); ++j)
        if (j != i) by_distance.emplace_back((points.row(i) - points.row(j)).squaredNorm(), j);
      std::sort(by_distance.begin(), by_distance.end());
      for (int s = 0; s < k; ++s) {
        expected.emplace(i, by_distance[s].second);
        expected.emplace(by_distance[s].second, i);
      }
    }
    const NeighborhoodGraph one = knn_graph(points, k, {.threads = 1});
    EXPECT_EQ(half_edges(one), expected);
    const NeighborhoodGraph many = knn_graph(points, k, {.threads = 3});
    EXPECT_EQ(one.neighbors, many.neighbors);
    EXPECT_EQ(one.lengths, many.lengths);
    for (int v = 0; v < one.vertex_count(); ++v) EXPECT_GE(one.degree(v), k);
  }
  // More neighbours than points: the complete graph.
  const NeighborhoodGraph complete = knn_graph(points.topRows(5), 50);
  EXPECT_EQ(complete.half_edge_count(), 20);
}

TEST(SegmentNeighborhoodGraph, DuplicatesGetZeroLengthEdges) {
  Points points(3, 3);
  points << 0, 0, 0, 0, 0, 0, 1, 0, 0;
  const NeighborhoodGraph graph = rips_graph(points, 0.5);
  ASSERT_EQ(half_edges(graph), (EdgeSet{{0, 1}, {1, 0}}));
  EXPECT_EQ(graph.lengths[0], 0.0);
  EXPECT_EQ(rips_graph(points, 1.0).half_edge_count(), 2) << "|p - q| < mu is strict";
  EXPECT_EQ(rips_graph(points, 1.0 + 1e-12).half_edge_count(), 6);
}

TEST(SegmentNeighborhoodGraph, FromEdgesKeepsShortestOnceAndDropsLoops) {
  Eigen::MatrixX2i edges(5, 2);
  edges << 0, 1, 1, 0, 2, 2, 3, 1, 1, 3;
  Eigen::VectorXd lengths(5);
  lengths << 2.0, 1.5, 1.0, 0.25, 4.0;
  const NeighborhoodGraph graph = graph_from_edges(5, edges, lengths);
  EXPECT_EQ(half_edges(graph), (EdgeSet{{0, 1}, {1, 0}, {1, 3}, {3, 1}}));
  EXPECT_EQ(graph.offsets, (std::vector<std::int64_t>{0, 1, 3, 3, 4, 4}));
  EXPECT_EQ(graph.lengths, (std::vector<double>{1.5, 1.5, 0.25, 0.25}));
  EXPECT_THROW((void)graph_from_edges(3, edges, lengths), std::invalid_argument);
  EXPECT_THROW((void)graph_from_edges(5, edges, lengths.head(4)), std::invalid_argument);
  lengths[0] = -1.0;
  EXPECT_THROW((void)graph_from_edges(5, edges, lengths), std::invalid_argument);
  const NeighborhoodGraph empty = graph_from_edges(0, Eigen::MatrixX2i(0, 2), Eigen::VectorXd(0));
  EXPECT_EQ(empty.vertex_count(), 0);
}

TEST(SegmentNeighborhoodGraph, RejectsBadArguments) {
  const Points points = random_points(10, 1);
  EXPECT_THROW((void)rips_graph(points, 0.0), std::invalid_argument);
  EXPECT_THROW((void)rips_graph(points, std::nan("")), std::invalid_argument);
  EXPECT_THROW((void)rips_graph(points, 0.1, {.threads = -1}), std::invalid_argument);
  EXPECT_THROW((void)knn_graph(points, 0), std::invalid_argument);
  Points bad = points;
  bad(3, 1) = std::nan("");
  EXPECT_THROW((void)rips_graph(bad, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
