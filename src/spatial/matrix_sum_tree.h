// src/spatial/matrix_sum_tree.h — a kd-tree whose nodes hold the sum of their points' matrices
// (internal to the convolution stage; design note §3).
//
// In: #P points and one symmetric 3×3 matrix per point. Out: ball queries
//   Σ_{p : |p − x| ≤ r} weight(|p − x|) · V(p)
// For the ball kernel (weight ≡ 1) a node whose box lies inside the ball is added whole, so the
// work follows the ball's boundary, not the number of points inside. Const queries are thread
// safe. The tree depends only on the point set and its order, not on the thread count.
#pragma once

#include "vcm/types.h"

#include <array>
#include <vector>

namespace vcm::detail {

/// The 6 distinct entries of a symmetric 3×3 matrix: xx, xy, xz, yy, yz, zz.
using PackedSymmetric = std::array<double, 6>;

PackedSymmetric pack(const Covariance& matrix);
Covariance unpack(const PackedSymmetric& packed);

class MatrixSumTree {
 public:
  MatrixSumTree(const Points& points, const CovarianceList& matrices);

  /// Σ V(p) over |p − center| ≤ radius (eq. 2.2).
  [[nodiscard]] Covariance ball_sum(const Eigen::Vector3d& center, double radius) const;

  /// Σ (1 − |p − center|/radius) V(p) over |p − center| ≤ radius (the normalised hat kernel).
  [[nodiscard]] Covariance hat_sum(const Eigen::Vector3d& center, double radius) const;

 private:
  struct Node {
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
    PackedSymmetric sum{};
    std::uint32_t begin = 0, end = 0;  // range in the permuted arrays
    std::int32_t left = -1, right = -1;  // children, -1 for a leaf
  };
  std::int32_t build(std::uint32_t begin, std::uint32_t end);
  // Σ weight_of(|p − x|²) V(p) over |p − x| ≤ r; whole nodes are added (weight 1) when allowed.
  template <class PointWeight>
  Covariance weighted_sum(const Eigen::Vector3d& center, double radius, bool add_whole_nodes,
                          PointWeight&& weight_of) const;

  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> positions_;   // permuted into tree order
  std::vector<PackedSymmetric> matrices_;    // permuted into tree order
  std::vector<std::uint32_t> order_;         // tree order → input row (build scratch)
};

}  // namespace vcm::detail
