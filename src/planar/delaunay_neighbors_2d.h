// src/planar/delaunay_neighbors_2d.h — the 2D Delaunay neighbours of every point (internal).
//
// In: #P by 2 points (copies allowed). Out: CSR lists over the rows: for each row, the
// representative rows of the sites joined to it by a Delaunay edge (never itself or a copy),
// from CGAL::Delaunay_triangulation_2 with exact predicates. Collinear input (dimension 1) gives
// each site its two neighbours along the line; a single site gets an empty list.
#pragma once

#include "vcm/planar/planar_vcm.h"

#include <cstddef>
#include <vector>

namespace vcm::detail {

struct DelaunayNeighbors2 {
  std::vector<Eigen::Index> site_of;  // #P: the smallest row with the same coordinates
  std::vector<int> copy_count;        // #P: how many rows share them
  std::vector<std::size_t> offsets;   // #P+1: neighbours of row i are indices[offsets[i] .. offsets[i+1])
  std::vector<Eigen::Index> indices;  // representative rows
};

[[nodiscard]] DelaunayNeighbors2 delaunay_neighbors_2d(const Points2& points);

}  // namespace vcm::detail
