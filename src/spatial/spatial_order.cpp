// src/spatial/spatial_order.cpp — see include/vcm/spatial/spatial_order.h.
#include "vcm/spatial/spatial_order.h"

#include "spatial/spatial_order.h"

namespace vcm {

std::vector<std::uint32_t> spatial_order(const Points& points) { return detail::spatial_order(points); }

}  // namespace vcm
