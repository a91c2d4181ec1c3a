// src/spatial/leaf_radius_search.h — radius queries for a whole leaf of query points at once
// (internal to the open-border test).
//
// In: #P points (kept by reference). Out: for the points of one leaf of a k-d tree over them (up
// to kSearchLanes points close together), every point within a radius of each, as (row, squared
// distance). The leaf's queries are tested together against each nearby leaf of points, one query
// per SIMD lane (common/simd.h), without a branch per pair; each query's squared distances are
// computed as nanoflann's, (x − p)² summed over x, y, z in order, so the same points are found.
// The order of the found points is fixed by the tree, which depends only on the points and their
// order.
#pragma once

#include "common/simd.h"
#include "spatial/coordinate_rows.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/types.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace vcm::detail {

/// Query points per leaf.
constexpr std::uint32_t kSearchLanes = 16;

class LeafRadiusSearch {
 public:
  explicit LeafRadiusSearch(const Points& points);

  [[nodiscard]] std::size_t leaf_count() const { return leaves_.size(); }

  /// The input rows of a leaf's points (at most kSearchLanes).
  [[nodiscard]] std::span<const std::uint32_t> leaf_rows(std::size_t leaf) const;

  /// The length of the diagonal of a leaf's bounding box (0 for a leaf of one point).
  [[nodiscard]] double leaf_diagonal(std::size_t leaf) const;

  /// found[i] = every point p with |p − x_i|² ≤ radius² (as nanoflann computes it), x_i the i-th
  /// point of the leaf; the vectors are cleared first.
  void within_radius(std::size_t leaf, double radius, std::array<std::vector<Neighbor>, kSearchLanes>& found,
                     SimdWidth width = widest_simd()) const;

 private:
  struct Node {
    Eigen::Vector3d box_min, box_max;
    std::uint32_t begin = 0, end = 0;    // range in tree order
    std::int32_t left = -1, right = -1;  // children, -1 for a leaf
  };
  void collect(std::int32_t node, const Node& query, double squared_radius, std::vector<std::uint32_t>& sources) const;

  std::vector<Node> nodes_;
  std::vector<std::int32_t> leaves_;      // leaf nodes, in tree order
  std::vector<std::uint32_t> input_row_;  // tree order → input row
  CoordinateRows coordinates_;            // the points in tree order, for the lanes
};

}  // namespace vcm::detail
