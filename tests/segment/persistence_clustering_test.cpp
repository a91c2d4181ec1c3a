// tests/segment/persistence_clustering_test.cpp — ToMATo against brute force on small graphs:
// the diagram from superlevel-set connectivity, the raw clusters from gradient ascent, the number
// of clusters from the prominences, hand-made functions, and τ from the largest gap.
#include "vcm/segment/persistence_clustering.h"

#include "support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <vector>

namespace vcm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Vertices reachable from `start` through vertices of rank <= max_rank (breadth first).
std::vector<int> superlevel_component(const NeighborhoodGraph& graph, const std::vector<int>& rank, int start, int max_rank) {
  std::vector<int> component{start};
  std::vector<char> seen(graph.vertex_count(), 0);
  seen[start] = 1;
  for (std::size_t head = 0; head < component.size(); ++head) {
    const int v = component[head];
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = graph.neighbors[e];
      if (!seen[u] && rank[u] <= max_rank) seen[u] = 1, component.push_back(u);
    }
  }
  return component;
}

struct BruteForce {
  std::vector<int> peaks;      // by rank
  std::vector<double> deaths;  // −inf: never
  std::vector<int> peak_of;    // per vertex: the peak reached by steepest ascent
  int components = 0;
};

// The 0-dimensional persistence of the superlevel sets, by definition: a peak (no higher
// neighbour) dies at the first level at which its component of {rank <= t} holds a higher vertex.
BruteForce brute_force(const NeighborhoodGraph& graph, const Eigen::VectorXd& density, const std::vector<std::int32_t>& order) {
  const int n = graph.vertex_count();
  std::vector<int> rank(n);
  for (int i = 0; i < n; ++i) rank[order[i]] = i;
  BruteForce result;
  for (int i = 0; i < n; ++i) {
    const int v = order[i];
    bool peak = true;
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) peak &= rank[graph.neighbors[e]] > i;
    if (!peak) continue;
    result.peaks.push_back(v);
    double death = -kInf;
    for (int t = i; t < n; ++t) {
      const std::vector<int> component = superlevel_component(graph, rank, v, t);
      if (std::any_of(component.begin(), component.end(), [&](int u) { return rank[u] < i; })) {
        death = density[order[t]];
        break;
      }
    }
    result.deaths.push_back(death);
    if (death == -kInf) ++result.components;
  }
  result.peak_of.resize(n);
  for (int v = 0; v < n; ++v) {
    int at = v;
    for (;;) {  // steepest ascent: the highest neighbour that is higher
      int best = at;
      for (std::int64_t e = graph.offsets[at]; e < graph.offsets[at + 1]; ++e)
        if (rank[graph.neighbors[e]] < rank[best]) best = graph.neighbors[e];
      if (best == at) break;
      at = best;
    }
    result.peak_of[v] = at;
  }
  return result;
}

// A random geometric graph with a random smooth-ish function: several bumps plus noise, no ties.
struct Case {
  NeighborhoodGraph graph;
  Eigen::VectorXd density;
};
Case random_case(int count, double mu, unsigned seed) {
  const Points points = testing::cube_volume_points(count, 1.0, seed);
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd density(count);
  std::vector<Eigen::Vector3d> bumps(5);
  for (auto& bump : bumps) bump = Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator));
  for (int v = 0; v < count; ++v) {
    double value = 0.1 * uniform(generator);
    for (const auto& bump : bumps) value += std::exp(-4.0 * (points.row(v).transpose() - bump).squaredNorm());
    density[v] = value;
  }
  return {rips_graph(points, mu), density};
}

TEST(SegmentPersistenceClustering, DiagramAndRawClustersEqualBruteForce) {
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    const Case c = random_case(300, seed == 4 ? 0.25 : 0.4, seed);  // seed 4: several components
    const std::vector<std::int32_t> order = decreasing_order(c.density);
    const PersistenceClustering result = persistence_clustering(c.graph, c.density, order, {.persistence_threshold = 0.05});
    const BruteForce expected = brute_force(c.graph, c.density, order);
    ASSERT_EQ(result.diagram.peaks.size(), static_cast<Eigen::Index>(expected.peaks.size()));
    for (std::size_t p = 0; p < expected.peaks.size(); ++p) {
      EXPECT_EQ(result.diagram.peaks[p], expected.peaks[p]);
      EXPECT_EQ(result.diagram.births[p], c.density[expected.peaks[p]]);
      EXPECT_EQ(result.diagram.deaths[p], expected.deaths[p]) << "peak " << p;
    }
    for (int v = 0; v < c.graph.vertex_count(); ++v)
      EXPECT_EQ(result.diagram.peaks[result.leaf_labels[v]], expected.peak_of[v]) << v;
    // K = peaks more prominent than τ + one per connected component; each such peak heads its
    // own cluster, numbered by birth.
    const Eigen::VectorXd prominences = result.diagram.prominences();
    std::vector<int> kept;
    for (Eigen::Index p = 0; p < prominences.size(); ++p)
      if (prominences[p] > 0.05) kept.push_back(result.diagram.peaks[p]);
    ASSERT_EQ(result.cluster_count, static_cast<int>(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(result.labels[kept[k]], static_cast<int>(k));
    EXPECT_GE(static_cast<int>(kept.size()), expected.components);
    // every cluster is a union of raw clusters (a merge never splits one)
    for (int v = 0; v < c.graph.vertex_count(); ++v)
      EXPECT_EQ(result.labels[v], result.labels[result.diagram.peaks[result.leaf_labels[v]]]);
  }
}

TEST(SegmentPersistenceClustering, ExtremeThresholds) {
  const Case c = random_case(300, 0.25, 4);
  const std::vector<std::int32_t> order = decreasing_order(c.density);
  const BruteForce expected = brute_force(c.graph, c.density, order);
  // τ = 0 with no ties: nothing merges, one cluster per peak.
  const PersistenceClustering all = persistence_clustering(c.graph, c.density, decreasing_order(c.density), {.persistence_threshold = 0.0});
  EXPECT_EQ(all.cluster_count, static_cast<int>(expected.peaks.size()));
  // τ = ∞: one cluster per connected component, which is the component.
  const PersistenceClustering none = persistence_clustering(c.graph, c.density, decreasing_order(c.density), {.persistence_threshold = kInf});
  EXPECT_EQ(none.cluster_count, expected.components);
  std::vector<int> rank(c.graph.vertex_count(), 0);
  for (int v = 0; v < c.graph.vertex_count(); ++v) {
    const std::vector<int> component = superlevel_component(c.graph, rank, v, 0);
    for (const int u : component) ASSERT_EQ(none.labels[u], none.labels[v]);
  }
}

// A path with three bumps of heights 5, 3 and 3.5 separated by valleys at 1 and 2:
//   index   0  1  2  3  4  5  6  7  8
//   value   4  5  4  1  3  2  3.5 2.5 0
// Peaks: 1 (5, essential), 6 (3.5, dies at 1 → prominence 2.5), 4 (3, dies at 2 → 1).
TEST(SegmentPersistenceClustering, PathByHand) {
  Eigen::MatrixX2i edges(8, 2);
  for (int v = 0; v < 8; ++v) edges.row(v) << v, v + 1;
  const NeighborhoodGraph graph = graph_from_edges(9, edges, Eigen::VectorXd::Ones(8));
  Eigen::VectorXd density(9);
  density << 4, 5, 4, 1, 3, 2, 3.5, 2.5, 0;
  const PersistenceClustering loose = persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 0.5});
  EXPECT_EQ(loose.diagram.peaks, Eigen::Vector3i(1, 6, 4));
  EXPECT_EQ(loose.diagram.deaths, Eigen::Vector3d(-kInf, 1.0, 2.0));
  EXPECT_EQ(loose.diagram.prominences(), Eigen::Vector3d(kInf, 2.5, 1.0));
  Eigen::VectorXi labels(9);
  labels << 0, 0, 0, 0, 2, 1, 1, 1, 1;  // vertex 3 (value 1) joins its higher neighbour 2; 5 joins 6
  EXPECT_EQ(loose.labels, labels);
  const PersistenceClustering middle = persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 1.0});
  labels << 0, 0, 0, 0, 1, 1, 1, 1, 1;  // prominence 1 <= τ: bump 4 joins the bump across valley 5
  EXPECT_EQ(middle.labels, labels);
  EXPECT_EQ(persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 2.5}).cluster_count, 1);
  // τ from the largest gap of {2.5, 1, 0}: between 2.5 and 1, so τ = 1.75 and two clusters.
  const PersistenceClustering automatic = persistence_clustering(graph, density, decreasing_order(density));
  EXPECT_DOUBLE_EQ(automatic.persistence_threshold, 1.75);
  EXPECT_EQ(automatic.cluster_count, 2);
  // τ = 1 leaves clusters of 4 (vertices 0..3) and 5 (4..8): min size 4 keeps both, 5 merges.
  EXPECT_EQ(persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 1.0, .min_cluster_size = 4}).cluster_count, 2);
  const PersistenceClustering merged = persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 1.0, .min_cluster_size = 5});
  EXPECT_EQ(merged.cluster_count, 1);
  EXPECT_EQ(merged.labels, Eigen::VectorXi::Zero(9));
  // loose τ, min size 2: the one-vertex cluster {4} goes to the neighbour it shares most edges
  // with: 3 (label 0) and 5 (label 1) one each, so the older, label 0.
  const PersistenceClustering small = persistence_clustering(graph, density, decreasing_order(density), {.persistence_threshold = 0.5, .min_cluster_size = 2});
  labels << 0, 0, 0, 0, 0, 1, 1, 1, 1;
  EXPECT_EQ(small.labels, labels);
}

TEST(SegmentPersistenceClustering, TiesAndInfinity) {
  // Equal values on a connected graph (g = +inf without features): one cluster for any τ >= 0.
  Eigen::MatrixX2i edges(3, 2);
  edges << 0, 1, 1, 2, 2, 3;
  const NeighborhoodGraph graph = graph_from_edges(5, edges, Eigen::VectorXd::Ones(3));
  const Eigen::VectorXd flat = Eigen::VectorXd::Constant(5, kInf);
  // order 3, 0, 1, 2, 4 makes 3 and 0 peaks; they meet at 1 or 2 with prominence ∞ − ∞ := 0
  const PersistenceClustering result = persistence_clustering(graph, flat, std::vector<std::int32_t>{3, 0, 1, 2, 4});
  EXPECT_EQ(result.diagram.peaks.size(), 3);  // 3, 0 and the isolated 4
  EXPECT_EQ(result.persistence_threshold, 0.0);
  EXPECT_EQ(result.cluster_count, 2);
  EXPECT_EQ(result.labels, (Eigen::VectorXi(5) << 0, 0, 0, 0, 1).finished());
  // Ties broken by position.
  Points positions(3, 3);
  positions << 1, 0, 0, 0, 5, 0, 0, 2, 0;
  EXPECT_EQ(decreasing_order(Eigen::Vector3d(1, 1, 2), &positions), (std::vector<std::int32_t>{2, 1, 0}));
  EXPECT_EQ(decreasing_order(Eigen::Vector3d(1, 1, 2)), (std::vector<std::int32_t>{2, 0, 1}));
}

TEST(SegmentPersistenceClustering, ChooseThresholdFromLargestGap) {
  PersistenceDiagram diagram;
  diagram.births = Eigen::VectorXd::LinSpaced(6, 10, 15);
  diagram.deaths.resize(6);
  // prominences ∞, 9.0, 8.5, 0.3, 0.2, 0 (tie) → gaps 0.5, 8.2, 0.1, 0.2: τ = (8.5 + 0.3)/2
  diagram.deaths << -kInf, 11 - 9.0, 12 - 8.5, 13 - 0.3, 14 - 0.2, 15;
  EXPECT_NEAR(choose_persistence_threshold(diagram), 4.4, 1e-12);
  diagram.deaths << -kInf, -kInf, 12, 13, 14, 15;  // only ties: τ = 0
  EXPECT_EQ(choose_persistence_threshold(diagram), 0.0);
}

TEST(SegmentPersistenceClustering, RejectsBadArguments) {
  const Case c = random_case(50, 0.5, 1);
  EXPECT_THROW((void)persistence_clustering(c.graph, c.density.head(49), decreasing_order(c.density.head(49))), std::invalid_argument);
  EXPECT_THROW((void)persistence_clustering(c.graph, c.density, decreasing_order(c.density), {.persistence_threshold = -1.0}), std::invalid_argument);
  EXPECT_THROW((void)persistence_clustering(c.graph, c.density, decreasing_order(c.density), {.min_cluster_size = -1}), std::invalid_argument);
  std::vector<std::int32_t> order = decreasing_order(c.density);
  std::swap(order[0], order[1]);
  EXPECT_THROW((void)persistence_clustering(c.graph, c.density, order), std::invalid_argument);
  order[0] = order[1];
  EXPECT_THROW((void)persistence_clustering(c.graph, c.density, order), std::invalid_argument);
  Eigen::VectorXd bad = c.density;
  bad[3] = std::nan("");
  EXPECT_THROW((void)persistence_clustering(c.graph, bad, std::vector<std::int32_t>(50)), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
