// src/spatial/spatial_order.h — a cache-friendly processing order for per-point loops (internal).
//
// In: #P points. Out: a permutation of 0..#P−1 along a Morton (Z-order) curve of the points'
// bounding box. Per-point stages (cells, convolution queries) visit points in this order so that
// consecutive points read the same neighbours and tree nodes from cache; on machines where a
// cache miss costs hundreds of nanoseconds this is several times faster than input order.
// The order changes only which thread computes a point when, never its result.
#pragma once

#include "vcm/types.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vcm::detail {

inline std::uint64_t spread_bits(std::uint64_t x) {  // 21 bits → every third bit of 63
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

inline std::vector<std::uint32_t> spatial_order(const Points& points) {
  const auto count = static_cast<std::uint32_t>(points.rows());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(count);
  if (count == 0) return {};
  const Eigen::RowVector3d lo = points.colwise().minCoeff();
  const Eigen::RowVector3d extent = (points.colwise().maxCoeff() - lo).cwiseMax(1e-300);
  const double cells = static_cast<double>((1u << 21) - 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double unit = (points(i, axis) - lo[axis]) / extent[axis];
      code |= spread_bits(static_cast<std::uint64_t>(std::clamp(unit, 0.0, 1.0) * cells)) << axis;
    }
    keyed[i] = {code, i};
  }
  // Rows the caller already sorted (the CLI sorts once; the stages it calls sort again) cost one
  // pass instead of a sort.
  if (!std::is_sorted(keyed.begin(), keyed.end())) std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(count);
  for (std::uint32_t k = 0; k < count; ++k) order[k] = keyed[k].second;
  return order;
}

}  // namespace vcm::detail
