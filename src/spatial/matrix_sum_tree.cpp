// src/spatial/matrix_sum_tree.cpp — see matrix_sum_tree.h.
#include "spatial/matrix_sum_tree.h"

#include "common/parallel.h"
#include "spatial/leaf_ball_sums.h"
#include "spatial/median_split.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace vcm::detail {
namespace {

constexpr std::uint32_t kLeafSize = kLeafLanes;  // a leaf's queries fill the kernel's lanes
// Query groups: the subtrees of at most this many points whose parent holds more. A fixed rule,
// so that the order in which each point's sum is accumulated does not depend on the thread count.
constexpr std::uint32_t kGroupPoints = 256;

void accumulate(PackedSymmetric& into, const PackedSymmetric& value, double weight = 1.0) {
  for (int k = 0; k < 6; ++k) into[k] += weight * value[k];
}

// The largest distance between a point of box a and a point of box b, squared (the smallest:
// squared_box_gap, median_split.h).
double squared_box_span(const Eigen::Vector3d& a_lo, const Eigen::Vector3d& a_hi, const Eigen::Vector3d& b_lo,
                        const Eigen::Vector3d& b_hi) {
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double span = std::max(b_hi[k] - a_lo[k], a_hi[k] - b_lo[k]);
    total += span * span;
  }
  return total;
}

}  // namespace

PackedSymmetric pack(const Covariance& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)};
}

Covariance unpack(const PackedSymmetric& s) {
  Covariance m;
  m << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
  return m;
}

MatrixSumTree::MatrixSumTree(const Points& points, const CovarianceList& matrices) {
  const auto count = static_cast<std::uint32_t>(points.rows());
  input_row_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) input_row_[i] = i;
  matrices_.resize(count);
  if (count == 0) return;
  std::unordered_map<std::uint32_t, std::uint32_t> memo;
  nodes_.resize(subtree_nodes(count, kLeafSize, memo));
  coordinates_ = CoordinateRows(count, kLeafLanes);  // the kernel reads a leaf's lanes from any point
  // Each node's index follows from the sizes alone (preorder: left child next, then the right
  // subtree), so the two halves can be built at once and the tree is the same for any threads.
  build(points, matrices, memo, 0, 0, count);
}

void MatrixSumTree::build(const Points& points, const CovarianceList& matrices,
                          const std::unordered_map<std::uint32_t, std::uint32_t>& memo, std::int32_t index,
                          std::uint32_t begin, std::uint32_t end) {
  Node& node = nodes_[index];
  node.begin = begin;
  node.end = end;
  const auto size = end - begin;
  const auto node_count = [&](std::uint32_t n) { return n <= kLeafSize ? 1u : memo.at(n); };
  node.subtree_end = index + static_cast<std::int32_t>(node_count(size));
  if (size <= kLeafSize) {
    // A leaf: its points and matrices, permuted into tree order so leaves read contiguous memory.
    for (std::uint32_t i = begin; i < end; ++i) {
      coordinates_.set(i, points, input_row_[i]);
      matrices_[i] = pack(matrices[input_row_[i]]);
    }
    node.box_min = node.box_max = coordinates_.position(begin);
    for (std::uint32_t i = begin; i < end; ++i) {
      node.box_min = node.box_min.cwiseMin(coordinates_.position(i));
      node.box_max = node.box_max.cwiseMax(coordinates_.position(i));
      accumulate(node.sum, matrices_[i]);
    }
    node.center = 0.5 * (node.box_min + node.box_max);
    for (std::uint32_t i = begin; i < end; ++i) node.reach = std::max(node.reach, (coordinates_.position(i) - node.center).norm());
    return;
  }
  const auto [lo, hi] = bounding_box(points, input_row_, begin, end);
  const std::uint32_t middle = split_at_median(points, input_row_, begin, end, lo, hi);
  node.left = index + 1;
  node.right = node.left + static_cast<std::int32_t>(node_count(size / 2));
  if (size > kParallelBuildPoints) {
    tbb::parallel_invoke([&] { build(points, matrices, memo, node.left, begin, middle); },
                         [&] { build(points, matrices, memo, node.right, middle, end); });
  } else {
    build(points, matrices, memo, node.left, begin, middle);
    build(points, matrices, memo, node.right, middle, end);
  }
  const Node& left = nodes_[node.left];
  const Node& right = nodes_[node.right];
  node.box_min = left.box_min.cwiseMin(right.box_min);
  node.box_max = left.box_max.cwiseMax(right.box_max);
  node.center = 0.5 * (node.box_min + node.box_max);
  node.sum = left.sum;
  accumulate(node.sum, right.sum);
}

// The sums of one query group (the subtree of node `root`): a matrix per node of the subtree,
// added to all of its points at the end, and a matrix per point, stored by entry.
struct MatrixSumTree::GroupSums {
  double radius = 0.0, squared_radius = 0.0;
  bool ball = true;
  SimdWidth simd = SimdWidth::Sse2;
  std::int32_t root = 0;
  std::uint32_t first_point = 0;
  std::vector<PackedSymmetric> node_sums;
  // Six rows (the packed entries), one column per point of the group, each row padded by
  // kLeafLanes so that the kernel may read a whole leaf's lanes from any point.
  std::vector<double> point_sums;
  std::size_t stride = 0;
  double& point_sum(std::uint32_t point, int entry) { return point_sums[entry * stride + (point - first_point)]; }
};

void MatrixSumTree::leaf_pair(const Node& query, const Node& source, GroupSums& sums) const {
  if (sums.ball) {  // every query of the leaf against every point, in SIMD lanes (leaf_ball_sums.h)
    LeafQueries queries{};
    for (int axis = 0; axis < 3; ++axis) queries.coordinates[axis] = coordinates_.row(axis) + query.begin;
    for (int k = 0; k < 6; ++k) queries.sums[k] = &sums.point_sum(query.begin, k);
    queries.count = query.end - query.begin;
    LeafSources sources{};
    for (int axis = 0; axis < 3; ++axis) sources.coordinates[axis] = coordinates_.row(axis) + source.begin;
    sources.matrices = matrices_.data() + source.begin;
    sources.count = source.end - source.begin;
    add_ball_sums(queries, sources, sums.squared_radius, sums.simd);
    return;
  }
  // The hat: a query beyond the leaf's bounding sphere by more than r gets weight 0 from every
  // point. The sphere's test can round the other way than the points' own, so it skips only with
  // a margin far above the rounding errors of |x − c| and of the reach (relative to r + reach)
  // and of coordinates as large as the centre's.
  const double margin = 1e-13 * (sums.radius + source.reach + source.center.cwiseAbs().maxCoeff());
  const double outside = sums.radius + margin + source.reach;
  for (std::uint32_t q = query.begin; q < query.end; ++q) {
    const Eigen::Vector3d x = coordinates_.position(q);
    if ((x - source.center).squaredNorm() > outside * outside) continue;
    PackedSymmetric total;  // a local copy stays in registers
    for (int k = 0; k < 6; ++k) total[k] = sums.point_sum(q, k);
    for (std::uint32_t p = source.begin; p < source.end; ++p) {
      // The hat's weight is 0 on the sphere |p − x| = r and beyond.
      const double squared = (coordinates_.position(p) - x).squaredNorm();
      accumulate(total, matrices_[p], std::max(0.0, 1.0 - std::sqrt(squared) / sums.radius));
    }
    for (int k = 0; k < 6; ++k) sums.point_sum(q, k) = total[k];
  }
}

void MatrixSumTree::traverse(std::int32_t query, std::int32_t source, GroupSums& sums) const {
  const Node& q = nodes_[query];
  const Node& s = nodes_[source];
  if (squared_box_gap(q.box_min, q.box_max, s.box_min, s.box_max) > sums.squared_radius) return;
  if (sums.ball && squared_box_span(q.box_min, q.box_max, s.box_min, s.box_max) <= sums.squared_radius) {
    accumulate(sums.node_sums[query - sums.root], s.sum);  // the whole source lies in every query ball
    return;
  }
  const bool query_leaf = q.left < 0, source_leaf = s.left < 0;
  if (query_leaf && source_leaf) return leaf_pair(q, s, sums);
  // Split the node with more points (the query when equal): both shrink at the same pace.
  if (source_leaf || (!query_leaf && q.end - q.begin >= s.end - s.begin)) {
    traverse(q.left, source, sums);
    traverse(q.right, source, sums);
  } else {
    traverse(query, s.left, sums);
    traverse(query, s.right, sums);
  }
}

CovarianceList MatrixSumTree::sums_at_points(double radius, bool ball, int threads,
                                             const ProgressCallback& progress) const {
  CovarianceList result(input_row_.size(), Covariance::Zero());
  if (nodes_.empty()) return result;
  const SimdWidth simd = widest_simd();
  std::vector<std::int32_t> groups;
  for (std::int32_t node = 0; node < static_cast<std::int32_t>(nodes_.size());) {
    const Node& n = nodes_[node];
    if (n.end - n.begin <= kGroupPoints || n.left < 0) {
      groups.push_back(node);
      node = n.subtree_end;  // skip the group's own subtree
    } else {
      ++node;
    }
  }
  const std::size_t points_per_progress = std::max<std::size_t>(1, input_row_.size() / groups.size());
  ProgressCallback group_progress = nullptr;
  if (progress)
    group_progress = [&](std::size_t done, std::size_t total) {
      progress(std::min(done * points_per_progress, input_row_.size()), total * points_per_progress);
    };
  for_each_index(
      groups.size(), threads, group_progress,
      [&](std::size_t g) {
        const Node& root = nodes_[groups[g]];
        thread_local GroupSums sums;
        sums.radius = radius;
        sums.squared_radius = radius * radius;
        sums.ball = ball;
        sums.simd = simd;
        sums.root = groups[g];
        sums.first_point = root.begin;
        sums.node_sums.assign(static_cast<std::size_t>(root.subtree_end - groups[g]), PackedSymmetric{});
        sums.stride = root.end - root.begin + kLeafLanes;
        sums.point_sums.assign(6 * sums.stride, 0.0);
        traverse(groups[g], 0, sums);
        // Push each node's sum down to its points (preorder: parents before children).
        for (std::int32_t node = groups[g]; node < root.subtree_end; ++node) {
          const Node& n = nodes_[node];
          const PackedSymmetric& whole = sums.node_sums[node - groups[g]];
          if (n.left >= 0) {
            accumulate(sums.node_sums[n.left - groups[g]], whole);
            accumulate(sums.node_sums[n.right - groups[g]], whole);
          } else {
            for (std::uint32_t i = n.begin; i < n.end; ++i)
              for (int k = 0; k < 6; ++k) sums.point_sum(i, k) += whole[k];
          }
        }
        for (std::uint32_t i = root.begin; i < root.end; ++i) {
          PackedSymmetric total;
          for (int k = 0; k < 6; ++k) total[k] = sums.point_sum(i, k);
          result[input_row_[i]] = unpack(total);
        }
      },
      1);
  return result;
}

CovarianceList MatrixSumTree::ball_sums(double radius, int threads, const ProgressCallback& progress) const {
  return sums_at_points(radius, true, threads, progress);
}

CovarianceList MatrixSumTree::hat_sums(double radius, int threads, const ProgressCallback& progress) const {
  return sums_at_points(radius, false, threads, progress);
}

}  // namespace vcm::detail
