// src/voronoi/clip_by_neighbors.h — Vor(p) ∩ [−R,R]³ from a list of neighbours (internal).
//
// In: the cloud, the site's row, the rows of its Delaunay neighbours (a superset of its Voronoi
// neighbours), R. Out: `cell` = the cube [−R,R]³ around p clipped by every bisector that can cut
// it, in coordinates centred at p, so it is exactly Vor(p) ∩ [−R,R]³.
#pragma once
#include "vcm/types.h"
#include "vcm/voronoi/convex_cell.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace vcm::detail {

// Clips the cube [−R,R]³ around p by the bisectors of the given neighbours, nearest first (fewer
// intermediate vertices). Bisectors at distance ≥ √3·R miss the cube.
inline void clip_by_neighbors(const Points& points, Eigen::Index site, const Eigen::Index* first,
                       const Eigen::Index* last, double offset_radius, ConvexCell& cell) {
  thread_local std::vector<std::pair<double, Eigen::Vector3d>> by_distance;
  by_distance.clear();
  const Eigen::Vector3d p = points.row(site).transpose();
  const double squared_reach = 12.0 * offset_radius * offset_radius;
  for (const Eigen::Index* neighbor = first; neighbor != last; ++neighbor) {
    const Eigen::Vector3d q = points.row(*neighbor).transpose() - p;
    const double squared = q.squaredNorm();
    if (squared < squared_reach) by_distance.emplace_back(squared, q);
  }
  std::sort(by_distance.begin(), by_distance.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  cell.reset_to_cube(offset_radius);
  const double tolerance = 1e-12 * offset_radius;
  for (const auto& [squared, q] : by_distance) cell.clip(q, 0.5 * squared, tolerance);
}

}  // namespace vcm::detail
