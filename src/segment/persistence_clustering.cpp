// src/segment/persistence_clustering.cpp — ToMATo [Chazal et al. 2013] over a CSR graph, in the
// hierarchical form of Gudhi's gudhi/clustering/_tomato.cc (one pass recording every merge, then
// a replay of the merges of prominence <= τ).
#include "vcm/segment/persistence_clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace vcm {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// birth − death, 0 when equal (∞ − ∞ included: such a peak is a tie, not a feature).
double prominence(double birth, double death) { return birth == death ? 0.0 : birth - death; }

// Union-find over cluster indices with union by rank exactly as boost::disjoint_sets::link
// (detail::link_sets): the root that results from a link is the same as Gudhi's, which decides
// the order in which the clusters met at one vertex are visited.
class DisjointSets {
 public:
  std::int32_t make_set() {
    parent_.push_back(static_cast<std::int32_t>(parent_.size()));
    rank_.push_back(0);
    return parent_.back();
  }
  std::int32_t find(std::int32_t x) {
    std::int32_t root = x;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[x] != root) x = std::exchange(parent_[x], root);  // full path compression
    return root;
  }
  void link(std::int32_t x, std::int32_t y) {
    x = find(x), y = find(y);
    if (x == y) return;
    if (rank_[x] > rank_[y]) {
      parent_[y] = x;
    } else {
      parent_[x] = y;
      if (rank_[x] == rank_[y]) ++rank_[y];
    }
  }

 private:
  std::vector<std::int32_t> parent_;
  std::vector<int> rank_;
};

// A merge recorded in the pass: the two raw clusters met, and the prominence of the younger peak.
struct Merge {
  std::int32_t first, second;
  double prominence;
};

void validate_density(const Eigen::VectorXd& density, std::int32_t vertex_count) {
  if (density.size() != vertex_count)
    throw std::invalid_argument("density: " + std::to_string(density.size()) + " values for a graph of " +
                                std::to_string(vertex_count) + " vertices");
  for (Eigen::Index v = 0; v < density.size(); ++v)
    if (std::isnan(density[v])) throw std::invalid_argument("density: value " + std::to_string(v) + " is NaN");
}

}  // namespace

Eigen::VectorXd PersistenceDiagram::prominences() const {
  Eigen::VectorXd result(births.size());
  for (Eigen::Index n = 0; n < births.size(); ++n)
    result[n] = deaths[n] == -kInfinity ? kInfinity : prominence(births[n], deaths[n]);
  return result;
}

std::vector<std::int32_t> decreasing_order(const Eigen::VectorXd& density, const Points* positions) {
  for (Eigen::Index v = 0; v < density.size(); ++v)
    if (std::isnan(density[v])) throw std::invalid_argument("density: value " + std::to_string(v) + " is NaN");
  if (positions != nullptr && positions->rows() != density.size())
    throw std::invalid_argument("positions: " + std::to_string(positions->rows()) + " rows for " +
                                std::to_string(density.size()) + " density values");
  std::vector<std::int32_t> order(static_cast<std::size_t>(density.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    if (density[a] != density[b]) return density[a] > density[b];
    if (positions != nullptr) {
      const Points& p = *positions;
      for (int axis = 0; axis < 3; ++axis)
        if (p(a, axis) != p(b, axis)) return p(a, axis) < p(b, axis);
    }
    return a < b;
  });
  return order;
}

double choose_persistence_threshold(const PersistenceDiagram& diagram) {
  std::vector<double> values;
  const Eigen::VectorXd prominences = diagram.prominences();
  for (const double p : prominences)
    if (std::isfinite(p) && p > 0.0) values.push_back(p);
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end(), std::greater<>());
  values.push_back(0.0);
  std::size_t widest = 0;
  for (std::size_t k = 1; k + 1 < values.size(); ++k)
    if (values[k] - values[k + 1] > values[widest] - values[widest + 1]) widest = k;
  return 0.5 * (values[widest] + values[widest + 1]);
}

PersistenceClustering persistence_clustering(const NeighborhoodGraph& graph, const Eigen::VectorXd& density,
                                             const std::vector<std::int32_t>& order,
                                             const PersistenceClusteringOptions& options) {
  const std::int32_t vertex_count = graph.vertex_count();
  validate_density(density, vertex_count);
  const double tau = options.persistence_threshold;
  if (!std::isnan(tau) && !(tau >= 0.0))
    throw std::invalid_argument("persistence_threshold must be >= 0 (or NaN: from the diagram), got " + std::to_string(tau));
  if (options.min_cluster_size < 0)
    throw std::invalid_argument("min_cluster_size must be >= 0, got " + std::to_string(options.min_cluster_size));
  if (order.size() != static_cast<std::size_t>(vertex_count))
    throw std::invalid_argument("order: " + std::to_string(order.size()) + " entries for a graph of " +
                                std::to_string(vertex_count) + " vertices");
  // rank[v]: position of v in the processing order.
  std::vector<std::int32_t> rank(order.size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::int32_t v = order[i];
    if (v < 0 || v >= vertex_count || rank[v] >= 0) throw std::invalid_argument("order: not a permutation of the vertices");
    if (i > 0 && density[v] > density[order[i - 1]])
      throw std::invalid_argument("order: density increases at position " + std::to_string(i));
    rank[v] = static_cast<std::int32_t>(i);
  }

  // Step 1–2: one pass in processing order. raw[i] is the raw cluster of the i-th processed vertex.
  std::vector<std::int32_t> raw(order.size());
  std::vector<std::int32_t> cluster_peak;  // raw cluster → rank of its peak (its creator)
  std::vector<std::int32_t> union_peak;    // union-find root → rank of the oldest peak of its set
  std::vector<double> deaths;              // raw cluster → death density (−inf: never)
  std::vector<Merge> merges;
  DisjointSets sets;
  std::vector<std::int32_t> processed;                     // ranks of the processed neighbours
  std::vector<std::pair<std::int32_t, std::int32_t>> met;  // (root, first raw cluster met in it)
  for (std::int32_t i = 0; i < vertex_count; ++i) {
    const std::int32_t v = order[i];
    processed.clear();
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
      if (rank[graph.neighbors[e]] < i) processed.push_back(rank[graph.neighbors[e]]);
    if (processed.empty()) {  // a peak: a new raw cluster
      const std::int32_t c = sets.make_set();
      cluster_peak.push_back(i);
      union_peak.push_back(i);
      deaths.push_back(-kInfinity);
      raw[i] = c;
      continue;
    }
    // Neighbours in processing order: the first is the highest, and in each other cluster the
    // first neighbour met gives the raw cluster the merge is recorded with.
    std::sort(processed.begin(), processed.end());
    const std::int32_t highest = processed.front();
    raw[i] = raw[highest];  // gradient ascent: join the highest neighbour's raw cluster
    met.clear();
    for (const std::int32_t k : processed) {
      const std::int32_t root = sets.find(raw[k]);
      if (std::none_of(met.begin(), met.end(), [root](const auto& m) { return m.first == root; })) met.emplace_back(root, raw[k]);
    }
    std::sort(met.begin(), met.end());  // by root, as Gudhi's flat_map
    const std::int32_t rj = raw[highest];
    std::int32_t cj = sets.find(rj);
    const std::int32_t original_cj = cj;
    for (const auto& [ck, rk] : met) {
      if (ck == original_cj) continue;
      // Elder rule: the younger of the two peaks dies here.
      const std::int32_t peak_j = union_peak[cj], peak_k = union_peak[ck];
      const std::int32_t young = std::max(peak_j, peak_k), old = std::min(peak_j, peak_k);
      const double birth = density[order[young]], death = density[v];
      deaths[raw[young]] = death;
      sets.link(cj, ck);
      cj = sets.find(cj);
      union_peak[cj] = old;
      merges.push_back({rj, rk, prominence(birth, death)});
    }
  }

  PersistenceClustering result;
  const auto peak_count = static_cast<std::int32_t>(cluster_peak.size());
  result.diagram.peaks.resize(peak_count);
  result.diagram.births.resize(peak_count);
  result.diagram.deaths.resize(peak_count);
  for (std::int32_t c = 0; c < peak_count; ++c) {
    result.diagram.peaks[c] = order[cluster_peak[c]];
    result.diagram.births[c] = density[order[cluster_peak[c]]];
    result.diagram.deaths[c] = deaths[c];
  }
  result.leaf_labels.resize(vertex_count);
  for (std::int32_t i = 0; i < vertex_count; ++i) result.leaf_labels[order[i]] = raw[i];
  result.persistence_threshold = std::isnan(tau) ? choose_persistence_threshold(result.diagram) : tau;

  // Step 3: the raw clusters joined by the merges of prominence <= τ.
  DisjointSets final_sets;
  for (std::int32_t c = 0; c < peak_count; ++c) final_sets.make_set();
  for (const Merge& merge : merges)
    if (merge.prominence <= result.persistence_threshold) final_sets.link(merge.first, merge.second);
  // cluster_of[c]: the oldest raw cluster of c's set (raw clusters are numbered by birth).
  std::vector<std::int32_t> cluster_of(static_cast<std::size_t>(peak_count));
  std::vector<std::int32_t> oldest(static_cast<std::size_t>(peak_count), -1);
  for (std::int32_t c = 0; c < peak_count; ++c) {
    const std::int32_t root = final_sets.find(c);
    if (oldest[root] < 0) oldest[root] = c;
    cluster_of[c] = oldest[root];
  }

  // Step 4: clusters smaller than min_cluster_size go to the neighbour cluster they share the
  // most half-edges with (smallest first, the younger first on equal sizes; ties: the older).
  std::vector<std::int32_t> vertex_cluster(static_cast<std::size_t>(vertex_count));
  for (std::int32_t v = 0; v < vertex_count; ++v) vertex_cluster[v] = cluster_of[result.leaf_labels[v]];
  if (options.min_cluster_size > 1) {
    std::map<std::int32_t, std::vector<std::int32_t>> members;  // cluster (oldest raw) → vertices
    for (std::int32_t v = 0; v < vertex_count; ++v) members[vertex_cluster[v]].push_back(v);
    std::vector<std::int32_t> stuck;  // small clusters without a neighbour
    for (;;) {
      std::int32_t smallest = -1;
      for (const auto& [cluster, vertices] : members) {
        if (static_cast<int>(vertices.size()) >= options.min_cluster_size) continue;
        if (std::find(stuck.begin(), stuck.end(), cluster) != stuck.end()) continue;
        if (smallest < 0 || vertices.size() < members[smallest].size() ||
            (vertices.size() == members[smallest].size() && cluster > smallest))
          smallest = cluster;
      }
      if (smallest < 0) break;
      std::map<std::int32_t, std::int64_t> shared;  // neighbour cluster → half-edges
      for (const std::int32_t v : members[smallest])
        for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
          const std::int32_t other = vertex_cluster[graph.neighbors[e]];
          if (other != smallest) ++shared[other];
        }
      if (shared.empty()) {
        stuck.push_back(smallest);
        continue;
      }
      std::int32_t target = shared.begin()->first;
      for (const auto& [cluster, count] : shared)
        if (count > shared[target]) target = cluster;  // map order: the older wins ties
      std::vector<std::int32_t>& into = members[target];
      for (const std::int32_t v : members[smallest]) {
        vertex_cluster[v] = target;
        into.push_back(v);
      }
      members.erase(smallest);
    }
  }

  // Labels 0..K−1 by the birth rank of each cluster's oldest raw cluster.
  std::vector<char> used(static_cast<std::size_t>(peak_count), 0);
  for (std::int32_t v = 0; v < vertex_count; ++v) used[vertex_cluster[v]] = 1;
  std::vector<std::int32_t> label_of(static_cast<std::size_t>(peak_count), -1);
  int next = 0;
  for (std::int32_t c = 0; c < peak_count; ++c)
    if (used[c]) label_of[c] = next++;
  result.labels.resize(vertex_count);
  for (std::int32_t v = 0; v < vertex_count; ++v) result.labels[v] = label_of[vertex_cluster[v]];
  result.cluster_count = next;
  return result;
}

}  // namespace vcm
