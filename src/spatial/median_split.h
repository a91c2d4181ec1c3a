// src/spatial/median_split.h — the balanced k-d split and box distance shared by the range-sum
// tree and the leaf radius search (internal).
//
// In: the points and a permutation of their rows. A node over rows[begin, end) is split at
// middle = begin + (end − begin)/2 along the longest axis of its box, ties broken by row, so the
// tree depends only on the set of points and their order. Sizes are halved until a leaf holds at
// most `leaf_size` points, so the tree's shape — and every node's preorder index — follows from
// the point count alone, and the two halves of a node can be built at once.
#pragma once

#include "vcm/types.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vcm::detail {

/// Subtrees with more points than this are built in parallel with their sibling.
constexpr std::uint32_t kParallelBuildPoints = 32768;

/// Nodes of the subtree over `count` points: a leaf, or a node and the subtrees of ⌊count/2⌋ and
/// ⌈count/2⌉ points. Each level has at most two distinct sizes, so the memo stays tiny.
inline std::uint32_t subtree_nodes(std::uint32_t count, std::uint32_t leaf_size,
                                   std::unordered_map<std::uint32_t, std::uint32_t>& memo) {
  if (count <= leaf_size) return 1;
  if (const auto found = memo.find(count); found != memo.end()) return found->second;
  const std::uint32_t nodes =
      1 + subtree_nodes(count / 2, leaf_size, memo) + subtree_nodes(count - count / 2, leaf_size, memo);
  memo.emplace(count, nodes);
  return nodes;
}

/// The bounding box of the points rows[begin, end) (begin < end).
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const Points& points, const std::vector<std::uint32_t>& rows,
                                                                std::uint32_t begin, std::uint32_t end) {
  Eigen::Vector3d lo = points.row(rows[begin]).transpose(), hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points.row(rows[i]).transpose());
    hi = hi.cwiseMax(points.row(rows[i]).transpose());
  }
  return {lo, hi};
}

/// Reorders rows[begin, end) so that the first half lies at or below the second along the longest
/// axis of the box [lo, hi] (ties by row); returns where the second half starts.
inline std::uint32_t split_at_median(const Points& points, std::vector<std::uint32_t>& rows, std::uint32_t begin,
                                     std::uint32_t end, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t middle = begin + (end - begin) / 2;
  std::nth_element(rows.begin() + begin, rows.begin() + middle, rows.begin() + end, [&](std::uint32_t a, std::uint32_t b) {
    const double pa = points(a, axis), pb = points(b, axis);
    return pa < pb || (pa == pb && a < b);
  });
  return middle;
}

/// The smallest distance between a point of box a and a point of box b, squared: a lower bound on
/// every pair's computed distance too (each coordinate difference is at least the gap, and
/// rounding is monotone).
inline double squared_box_gap(const Eigen::Vector3d& a_lo, const Eigen::Vector3d& a_hi, const Eigen::Vector3d& b_lo,
                              const Eigen::Vector3d& b_hi) {
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({b_lo[k] - a_hi[k], a_lo[k] - b_hi[k], 0.0});
    total += gap * gap;
  }
  return total;
}

}  // namespace vcm::detail
