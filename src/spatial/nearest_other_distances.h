// src/spatial/nearest_other_distances.h — each point's distance to its nearest other point
// (internal: the size of delaunay_neighbors()' perturbation).
//
// In: #P distinct points (no two rows equal). Out: #P distances, entry i = min over j ≠ i of
// |p_i − p_j|, the squared distance summed over x, y, z in order as nanoflann computes it, then its
// square root: the same bits as a 2-nearest nanoflann search. 0 for every point when #P < 2.
#pragma once

#include "vcm/types.h"

#include <vector>

namespace vcm::detail {

[[nodiscard]] std::vector<double> nearest_other_distances(const Points& points);

}  // namespace vcm::detail
