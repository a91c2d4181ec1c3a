// src/spatial/spatial_order.cpp — see include/vcm/spatial/spatial_order.h and spatial/spatial_order.h.
#include "vcm/spatial/spatial_order.h"

#include "spatial/spatial_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <utility>

namespace vcm {
namespace detail {
namespace {

std::uint64_t spread_bits(std::uint64_t x) {  // 21 bits → every third bit of 63
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const Points& points) {
  const auto count = static_cast<std::uint32_t>(points.rows());
  if (count == 0) return {};
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(count);
  const Eigen::RowVector3d lo = points.colwise().minCoeff();
  const Eigen::RowVector3d extent = (points.colwise().maxCoeff() - lo).cwiseMax(1e-300);
  const double cells = static_cast<double>((1u << 21) - 1);
  // In parallel (1M points: 0.13-0.17 s serial, the longest step before the triangulation); the
  // keys are distinct (the row breaks ties), so any sort gives the same order.
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, count, 16384), [&](const tbb::blocked_range<std::uint32_t>& rows) {
    for (std::uint32_t i = rows.begin(); i != rows.end(); ++i) {
      std::uint64_t code = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const double unit = (points(i, axis) - lo[axis]) / extent[axis];
        code |= spread_bits(static_cast<std::uint64_t>(std::clamp(unit, 0.0, 1.0) * cells)) << axis;
      }
      keyed[i] = {code, i};
    }
  });
  // Rows the caller already sorted (vcm::estimate sorts once; the stages it calls sort again) cost one
  // pass instead of a sort.
  if (!std::is_sorted(keyed.begin(), keyed.end())) tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(count);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, count, 16384), [&](const tbb::blocked_range<std::uint32_t>& ranks) {
    for (std::uint32_t k = ranks.begin(); k != ranks.end(); ++k) order[k] = keyed[k].second;
  });
  return order;
}

}  // namespace detail

std::vector<std::uint32_t> spatial_order(const Points& points) { return detail::spatial_order(points); }

}  // namespace vcm
