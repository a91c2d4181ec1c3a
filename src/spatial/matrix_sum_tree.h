// src/spatial/matrix_sum_tree.h — a kd-tree whose nodes hold the sum of their points' matrices
// (internal to the convolution stage; docs/method.md, "Convolution").
//
// In: #P points and one symmetric 3×3 matrix per point. Out: for every point x of the tree,
//   Σ_{p : |p − x| ≤ r} weight(|p − x|) · V(p)
// computed for all points at once by a dual-tree traversal: a group of nearby query points
// walks the tree together, and a node that lies within r of the whole group (ball kernel,
// weight ≡ 1) is added to the group once, whole. The work follows the balls' boundaries, not the
// number of points inside, and is shared by the group. Each point's sum is accumulated in an
// order fixed by the tree, which depends only on the point set and its order: results do not
// depend on the thread count.
#pragma once

#include "spatial/coordinate_rows.h"
#include "vcm/types.h"

#include <array>
#include <unordered_map>
#include <vector>

namespace vcm::detail {

/// The 6 distinct entries of a symmetric 3×3 matrix: xx, xy, xz, yy, yz, zz.
using PackedSymmetric = std::array<double, 6>;

PackedSymmetric pack(const Covariance& matrix);
Covariance unpack(const PackedSymmetric& packed);

class MatrixSumTree {
 public:
  MatrixSumTree(const Points& points, const CovarianceList& matrices);

  /// Entry i: Σ V(p) over |p − points.row(i)| ≤ radius (eq. 2.2), for every input point.
  [[nodiscard]] CovarianceList ball_sums(double radius, int threads, const ProgressCallback& progress) const;

  /// Entry i: Σ (1 − |p − points.row(i)|/radius) V(p) over |p − points.row(i)| ≤ radius (the
  /// normalised hat kernel), for every input point.
  [[nodiscard]] CovarianceList hat_sums(double radius, int threads, const ProgressCallback& progress) const;

 private:
  struct Node {
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
    PackedSymmetric sum{};
    std::uint32_t begin = 0, end = 0;    // range in the permuted arrays
    std::int32_t left = -1, right = -1;  // children, -1 for a leaf
    std::int32_t subtree_end = 0;        // one past the last node of the subtree (preorder)
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  // of the box; every point lies within
    double reach = 0.0;                                // `reach` of it
  };
  struct GroupSums;  // the running sums of one group of query points
  void build(const Points& points, const CovarianceList& matrices,
             const std::unordered_map<std::uint32_t, std::uint32_t>& subtree_nodes, std::int32_t index,
             std::uint32_t begin, std::uint32_t end);
  CovarianceList sums_at_points(double radius, bool ball, int threads, const ProgressCallback& progress) const;
  void traverse(std::int32_t query, std::int32_t source, GroupSums& sums) const;
  void leaf_pair(const Node& query, const Node& source, GroupSums& sums) const;

  std::vector<Node> nodes_;                  // preorder: a subtree is a contiguous range
  std::vector<PackedSymmetric> matrices_;    // permuted into tree order
  std::vector<std::uint32_t> input_row_;     // tree order → input row
  CoordinateRows coordinates_;               // the points in tree order, for the kernel's lanes
};

}  // namespace vcm::detail
