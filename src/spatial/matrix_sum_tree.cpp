// src/spatial/matrix_sum_tree.cpp — see matrix_sum_tree.h.
#include "spatial/matrix_sum_tree.h"

#include <algorithm>
#include <cmath>

namespace vcm::detail {
namespace {

constexpr std::uint32_t kLeafSize = 8;

void accumulate(PackedSymmetric& into, const PackedSymmetric& value, double weight = 1.0) {
  for (int k = 0; k < 6; ++k) into[k] += weight * value[k];
}

double squared_distance_to_box(const Eigen::Vector3d& x, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double below = lo[k] - x[k], above = x[k] - hi[k];
    const double gap = std::max({below, above, 0.0});
    total += gap * gap;
  }
  return total;
}

double squared_farthest_in_box(const Eigen::Vector3d& x, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double reach = std::max(x[k] - lo[k], hi[k] - x[k]);
    total += reach * reach;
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
  order_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) order_[i] = i;
  positions_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) positions_[i] = points.row(i).transpose();
  nodes_.reserve(2 * (count / kLeafSize + 1));
  if (count > 0) build(0, count);
  // Permute into tree order so leaves read contiguous memory.
  std::vector<Eigen::Vector3d> permuted(count);
  matrices_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    permuted[i] = points.row(order_[i]).transpose();
    matrices_[i] = pack(matrices[order_[i]]);
  }
  positions_ = std::move(permuted);
  // Subtree sums, children before parents (children have larger indices).
  for (auto node = static_cast<std::int64_t>(nodes_.size()) - 1; node >= 0; --node) {
    Node& n = nodes_[node];
    n.sum.fill(0.0);
    if (n.left < 0) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) accumulate(n.sum, matrices_[i]);
    } else {
      accumulate(n.sum, nodes_[n.left].sum);
      accumulate(n.sum, nodes_[n.right].sum);
    }
  }
  order_.clear();
  order_.shrink_to_fit();
}

std::int32_t MatrixSumTree::build(std::uint32_t begin, std::uint32_t end) {
  const auto index = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Eigen::Vector3d lo = positions_[order_[begin]], hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(positions_[order_[i]]);
    hi = hi.cwiseMax(positions_[order_[i]]);
  }
  nodes_[index].box_min = lo;
  nodes_[index].box_max = hi;
  nodes_[index].begin = begin;
  nodes_[index].end = end;
  if (end - begin <= kLeafSize) return index;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t middle = begin + (end - begin) / 2;
  // Ties broken by input row, so the tree depends on the set and order only.
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     const double pa = positions_[a][axis], pb = positions_[b][axis];
                     return pa < pb || (pa == pb && a < b);
                   });
  const std::int32_t left = build(begin, middle);
  const std::int32_t right = build(middle, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

template <class PointWeight>
Covariance MatrixSumTree::weighted_sum(const Eigen::Vector3d& center, double radius, bool add_whole_nodes,
                                       PointWeight&& weight_of) const {
  PackedSymmetric total{};
  if (nodes_.empty()) return unpack(total);
  const double squared_radius = radius * radius;
  std::array<std::int32_t, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (squared_distance_to_box(center, node.box_min, node.box_max) > squared_radius) continue;
    if (add_whole_nodes && squared_farthest_in_box(center, node.box_min, node.box_max) <= squared_radius) {
      accumulate(total, node.sum);  // eq. 2.2: the whole subtree lies in B(x, r)
      continue;
    }
    if (node.left < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const double squared = (positions_[i] - center).squaredNorm();
        if (squared <= squared_radius) accumulate(total, matrices_[i], weight_of(squared));
      }
      continue;
    }
    stack[top++] = node.left;
    stack[top++] = node.right;
  }
  return unpack(total);
}

Covariance MatrixSumTree::ball_sum(const Eigen::Vector3d& center, double radius) const {
  return weighted_sum(center, radius, true, [](double) { return 1.0; });
}

Covariance MatrixSumTree::hat_sum(const Eigen::Vector3d& center, double radius) const {
  // The hat's weight is 0 on the sphere |p − x| = r, so including it changes nothing.
  return weighted_sum(center, radius, false,
                      [radius](double squared) { return 1.0 - std::sqrt(squared) / radius; });
}

}  // namespace vcm::detail
