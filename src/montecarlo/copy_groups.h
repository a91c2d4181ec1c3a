// src/montecarlo/copy_groups.h — rows of a d-dimensional cloud with bit-identical coordinates
// (internal). As in compute_vcm, the k copies of a point are one Voronoi site and each receives
// V/k of that site, so sums over the cloud are as with one copy.
#pragma once

#include "vcm/montecarlo/points_nd.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace vcm::detail {

struct CopyGroups {
  std::vector<Eigen::Index> site_of;  // #P: the smallest row with the same coordinates
  std::vector<int> copy_count;        // #P: how many rows share them (1 = unique)
  bool has_copies = false;
};

inline CopyGroups copy_groups(const PointsNd& points) {
  const Eigen::Index count = points.rows(), dimension = points.cols();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  auto less = [&](Eigen::Index a, Eigen::Index b) {
    for (Eigen::Index k = 0; k < dimension; ++k)
      if (points(a, k) != points(b, k)) return points(a, k) < points(b, k);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  CopyGroups groups;
  groups.site_of.resize(order.size());
  groups.copy_count.resize(order.size());
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && points.row(order[end]) == points.row(order[begin])) ++end;
    for (std::size_t k = begin; k < end; ++k) {
      groups.site_of[static_cast<std::size_t>(order[k])] = order[begin];  // ties were ordered by row
      groups.copy_count[static_cast<std::size_t>(order[k])] = static_cast<int>(end - begin);
    }
    groups.has_copies = groups.has_copies || end - begin > 1;
    begin = end;
  }
  return groups;
}

}  // namespace vcm::detail
