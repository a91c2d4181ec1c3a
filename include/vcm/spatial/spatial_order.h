// include/vcm/spatial/spatial_order.h — a cache-friendly order of a point cloud.
//
// In: #P points. Out: a permutation of 0..#P−1 along a Morton (Z-order) curve of the points'
// bounding box (ties by row). Every stage reads the neighbours of each point; on a cloud stored in
// this order those reads are close in memory, which matters once the cloud outgrows the cache
// (`vcm estimate` sorts its input so, and writes its rows back in input order).
#pragma once

#include "vcm/types.h"

#include <cstdint>
#include <vector>

namespace vcm {

/// Entry k is the row of the k-th point along the Morton curve.
[[nodiscard]] std::vector<std::uint32_t> spatial_order(const Points& points);

}  // namespace vcm
