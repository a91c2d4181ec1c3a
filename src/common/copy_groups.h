// src/common/copy_groups.h — rows of a cloud (any dimension) with equal coordinates (internal).
//
// The k copies of a point are one Voronoi site: compute_vcm, planar_vcm and the Monte-Carlo
// estimators give each V/k of that site, so sums over the cloud are as with one copy. Equal means
// == on every coordinate (so −0.0 and 0.0 are copies). The groups do not depend on the row order
// beyond which row represents a group: the smallest.
#pragma once

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace vcm::detail {

struct CopyGroups {
  std::vector<Eigen::Index> site_of;  // #P: the smallest row with the same coordinates
  std::vector<int> copy_count;        // #P: how many rows share them (1 = unique)
  bool has_copies = false;
};

/// The rows in lexicographic order of their coordinates, ties by row. Sorting (first coordinate,
/// row) pairs keeps the comparisons in contiguous memory; the rare runs of equal first coordinates
/// are then ordered by the other coordinates and the row.
template <class Matrix>
std::vector<Eigen::Index> lexicographic_order(const Matrix& points) {
  std::vector<std::pair<double, Eigen::Index>> keyed(static_cast<std::size_t>(points.rows()));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keyed.size(), 16384), [&](const tbb::blocked_range<std::size_t>& rows) {
    for (std::size_t i = rows.begin(); i != rows.end(); ++i) keyed[i] = {points(static_cast<Eigen::Index>(i), 0), static_cast<Eigen::Index>(i)};
  });
  tbb::parallel_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (!(b.first < a.first) && a.second < b.second);
  });
  std::vector<Eigen::Index> order(keyed.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keyed.size(), 16384), [&](const tbb::blocked_range<std::size_t>& ranks) {
    for (std::size_t k = ranks.begin(); k != ranks.end(); ++k) order[k] = keyed[k].second;
  });
  for (std::size_t begin = 0; begin < keyed.size();) {
    std::size_t end = begin + 1;
    while (end < keyed.size() && keyed[end].first == keyed[begin].first) ++end;  // == : -0.0 and 0.0 tie
    if (end - begin > 1)
      std::sort(order.begin() + static_cast<std::ptrdiff_t>(begin), order.begin() + static_cast<std::ptrdiff_t>(end),
                [&](Eigen::Index a, Eigen::Index b) {
                  for (Eigen::Index k = 1; k < points.cols(); ++k)
                    if (points(a, k) != points(b, k)) return points(a, k) < points(b, k);
                  return a < b;
                });
    begin = end;
  }
  return order;
}

/// The groups of equal rows, from the rows in lexicographic_order (copies adjacent, by row).
template <class Matrix>
CopyGroups copy_groups(const Matrix& points, const std::vector<Eigen::Index>& order) {
  CopyGroups groups;
  groups.site_of.resize(order.size());
  groups.copy_count.resize(order.size());
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && points.row(order[end]) == points.row(order[begin])) ++end;
    for (std::size_t k = begin; k < end; ++k) {
      groups.site_of[static_cast<std::size_t>(order[k])] = order[begin];  // the smallest row: ties were ordered by row
      groups.copy_count[static_cast<std::size_t>(order[k])] = static_cast<int>(end - begin);
    }
    groups.has_copies = groups.has_copies || end - begin > 1;
    begin = end;
  }
  return groups;
}

template <class Matrix>
CopyGroups copy_groups(const Matrix& points) {
  return copy_groups(points, lexicographic_order(points));
}

}  // namespace vcm::detail
