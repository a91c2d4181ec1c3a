// src/spatial/matrix_sum_tree.cpp — see matrix_sum_tree.h.
#include "spatial/matrix_sum_tree.h"

#include "common/parallel.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace vcm::detail {
namespace {

constexpr std::uint32_t kLeafSize = 16;
// Query groups: the subtrees of at most this many points whose parent holds more. A fixed rule,
// so that the order in which each point's sum is accumulated does not depend on the thread count.
constexpr std::uint32_t kGroupPoints = 256;

void accumulate(PackedSymmetric& into, const PackedSymmetric& value, double weight = 1.0) {
  for (int k = 0; k < 6; ++k) into[k] += weight * value[k];
}

// The smallest and the largest distance between a point of box a and a point of box b, squared.
double squared_box_gap(const Eigen::Vector3d& a_lo, const Eigen::Vector3d& a_hi, const Eigen::Vector3d& b_lo,
                       const Eigen::Vector3d& b_hi) {
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({b_lo[k] - a_hi[k], a_lo[k] - b_hi[k], 0.0});
    total += gap * gap;
  }
  return total;
}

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

namespace {

// Nodes of the subtree over `count` points: a leaf, or a node and the subtrees of ⌊count/2⌋ and
// ⌈count/2⌉ points. Each level has at most two distinct sizes, so the memo stays tiny.
std::uint32_t subtree_nodes(std::uint32_t count, std::unordered_map<std::uint32_t, std::uint32_t>& memo) {
  if (count <= kLeafSize) return 1;
  if (const auto found = memo.find(count); found != memo.end()) return found->second;
  const std::uint32_t nodes = 1 + subtree_nodes(count / 2, memo) + subtree_nodes(count - count / 2, memo);
  memo.emplace(count, nodes);
  return nodes;
}

// Subtrees with more points than this are built in parallel with their sibling.
constexpr std::uint32_t kParallelBuildPoints = 32768;

}  // namespace

MatrixSumTree::MatrixSumTree(const Points& points, const CovarianceList& matrices) {
  const auto count = static_cast<std::uint32_t>(points.rows());
  input_row_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) input_row_[i] = i;
  positions_.resize(count);
  matrices_.resize(count);
  if (count == 0) return;
  std::unordered_map<std::uint32_t, std::uint32_t> memo;
  nodes_.resize(subtree_nodes(count, memo));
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
      positions_[i] = points.row(input_row_[i]).transpose();
      matrices_[i] = pack(matrices[input_row_[i]]);
    }
    node.box_min = node.box_max = positions_[begin];
    for (std::uint32_t i = begin; i < end; ++i) {
      node.box_min = node.box_min.cwiseMin(positions_[i]);
      node.box_max = node.box_max.cwiseMax(positions_[i]);
      accumulate(node.sum, matrices_[i]);
    }
    node.center = 0.5 * (node.box_min + node.box_max);
    for (std::uint32_t i = begin; i < end; ++i) node.reach = std::max(node.reach, (positions_[i] - node.center).norm());
    return;
  }
  Eigen::Vector3d lo = points.row(input_row_[begin]).transpose(), hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points.row(input_row_[i]).transpose());
    hi = hi.cwiseMax(points.row(input_row_[i]).transpose());
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t middle = begin + size / 2;
  // Ties broken by input row, so the tree depends on the set and order only.
  std::nth_element(input_row_.begin() + begin, input_row_.begin() + middle, input_row_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     const double pa = points(a, axis), pb = points(b, axis);
                     return pa < pb || (pa == pb && a < b);
                   });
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
// added to all of its points at the end, and a matrix per point.
struct MatrixSumTree::GroupSums {
  double radius = 0.0, squared_radius = 0.0;
  bool ball = true;
  std::int32_t root = 0;
  std::uint32_t first_point = 0;
  std::vector<PackedSymmetric> node_sums, point_sums;
};

void MatrixSumTree::leaf_pair(const Node& query, const Node& source, GroupSums& sums) const {
  // The leaf's bounding sphere decides more queries than its box: a tilted patch of surface
  // leaves most of its box empty. Unlike the box tests, the sphere's can round the other way
  // than the points' own, so it decides only with a margin far above the rounding errors of
  // |x − c| and of the reach (relative to r + reach) and of coordinates as large as the
  // centre's; points closer than that to the sphere are tested.
  const double margin = 1e-13 * (sums.radius + source.reach + source.center.cwiseAbs().maxCoeff());
  const double inside = sums.radius - margin - source.reach, outside = sums.radius + margin + source.reach;
  // Compared squared (no square root per pair); a negative `inside` admits no query.
  const double squared_inside = inside > 0.0 ? inside * inside : -1.0, squared_outside = outside * outside;
  for (std::uint32_t q = query.begin; q < query.end; ++q) {
    const Eigen::Vector3d x = positions_[q];
    const double squared_to_center = (x - source.center).squaredNorm();
    if (squared_to_center > squared_outside) continue;
    PackedSymmetric total = sums.point_sums[q - sums.first_point];  // a local copy stays in registers
    if (sums.ball && squared_to_center <= squared_inside) {
      accumulate(total, source.sum);  // eq. 2.2: the whole leaf lies in B(x, r)
    } else if (sums.ball) {
      // Without branches: about half of a straddling leaf's points lie inside, so a test per
      // point would be mispredicted half of the time. A weight of 0 adds +0 (finite matrices).
      for (std::uint32_t p = source.begin; p < source.end; ++p) {
        const double squared = (positions_[p] - x).squaredNorm();
        accumulate(total, matrices_[p], squared <= sums.squared_radius ? 1.0 : 0.0);
      }
    } else {
      for (std::uint32_t p = source.begin; p < source.end; ++p) {
        // The hat's weight is 0 on the sphere |p − x| = r and beyond.
        const double squared = (positions_[p] - x).squaredNorm();
        accumulate(total, matrices_[p], std::max(0.0, 1.0 - std::sqrt(squared) / sums.radius));
      }
    }
    sums.point_sums[q - sums.first_point] = total;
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
  CovarianceList result(positions_.size(), Covariance::Zero());
  if (nodes_.empty()) return result;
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
  const std::size_t points_per_progress = std::max<std::size_t>(1, positions_.size() / groups.size());
  ProgressCallback group_progress = nullptr;
  if (progress)
    group_progress = [&](std::size_t done, std::size_t total) {
      progress(std::min(done * points_per_progress, positions_.size()), total * points_per_progress);
    };
  for_each_index(
      groups.size(), threads, group_progress,
      [&](std::size_t g) {
        const Node& root = nodes_[groups[g]];
        thread_local GroupSums sums;
        sums.radius = radius;
        sums.squared_radius = radius * radius;
        sums.ball = ball;
        sums.root = groups[g];
        sums.first_point = root.begin;
        sums.node_sums.assign(static_cast<std::size_t>(root.subtree_end - groups[g]), PackedSymmetric{});
        sums.point_sums.assign(root.end - root.begin, PackedSymmetric{});
        traverse(groups[g], 0, sums);
        // Push each node's sum down to its points (preorder: parents before children).
        for (std::int32_t node = groups[g]; node < root.subtree_end; ++node) {
          const Node& n = nodes_[node];
          const PackedSymmetric& whole = sums.node_sums[node - groups[g]];
          if (n.left >= 0) {
            accumulate(sums.node_sums[n.left - groups[g]], whole);
            accumulate(sums.node_sums[n.right - groups[g]], whole);
          } else {
            for (std::uint32_t i = n.begin; i < n.end; ++i) accumulate(sums.point_sums[i - root.begin], whole);
          }
        }
        for (std::uint32_t i = root.begin; i < root.end; ++i)
          result[input_row_[i]] = unpack(sums.point_sums[i - root.begin]);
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
