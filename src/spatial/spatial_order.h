// src/spatial/spatial_order.h — a cache-friendly processing order for per-point loops (internal).
//
// In: #P points. Out: a permutation of 0..#P−1 along a Morton (Z-order) curve of the points'
// bounding box. Per-point stages (cells, convolution queries) visit points in this order so that
// consecutive points read the same neighbours and tree nodes from cache; on machines where a
// cache miss costs hundreds of nanoseconds this is several times faster than input order.
// The order changes only which thread computes a point when, never its result.
#pragma once

#include "vcm/types.h"

#include <cstdint>
#include <vector>

namespace vcm::detail {

/// The Morton order of the points' rows (ties by row); computed in parallel, the same for any
/// thread count.
std::vector<std::uint32_t> spatial_order(const Points& points);

}  // namespace vcm::detail
