// src/spatial/nearest_other_distances.cpp — see nearest_other_distances.h.
//
// The 16 points of a leaf are searched at once (spatial/leaf_radius_search.h), within a reach
// guessed from the leaf before and doubled until every point of the leaf has found another: the
// distances do not depend on the guess, and a walk serves 16 queries with a few source leaves
// each (1M points on two threads: 0.32-0.42 s with one 2-nearest nanoflann search per point,
// 0.19-0.21 s).
#include "spatial/nearest_other_distances.h"

#include "spatial/leaf_radius_search.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

namespace vcm::detail {

std::vector<double> nearest_other_distances(const Points& points) {
  const auto point_count = static_cast<std::size_t>(points.rows());
  std::vector<double> nearest(point_count, 0.0);
  if (point_count < 2) return nearest;
  const LeafRadiusSearch search(points);
  const Eigen::RowVector3d extent = points.colwise().maxCoeff() - points.colwise().minCoeff();
  // A reach that holds every point (they all lie in the box), so no leaf asks beyond it.
  const double largest_reach = 2.0 * extent.norm();
  tbb::enumerable_thread_specific<std::array<std::vector<Neighbor>, kSearchLanes>> scratch;
  tbb::enumerable_thread_specific<double> guesses(0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, search.leaf_count(), 64), [&](const tbb::blocked_range<std::size_t>& leaves) {
    std::array<std::vector<Neighbor>, kSearchLanes>& found = scratch.local();
    double& guess = guesses.local();
    for (std::size_t leaf = leaves.begin(); leaf != leaves.end(); ++leaf) {
      const std::span<const std::uint32_t> rows = search.leaf_rows(leaf);
      // Without a guess (a thread's first leaf), the diagonal of the leaf's own box: most of its
      // points have their nearest within it, and a reach that holds the whole cloud would make
      // every point a candidate (and the search's scratch #P slots a lane).
      double reach = guess;
      if (!(reach > 0.0)) {
        const double diagonal = search.leaf_diagonal(leaf);
        reach = diagonal > 0.0 ? std::min(diagonal, largest_reach) : largest_reach;
      }
      for (;;) {
        search.within_radius(leaf, reach, found);
        double farthest = 0.0;  // over the leaf's points, of the distance to their nearest other point
        bool every_point_found_one = true;
        for (std::size_t q = 0; q < rows.size(); ++q) {
          double closest = std::numeric_limits<double>::infinity();
          for (const Neighbor& neighbor : found[q])
            if (neighbor.index != static_cast<Eigen::Index>(rows[q])) closest = std::min(closest, neighbor.squared_distance);
          every_point_found_one = every_point_found_one && closest < std::numeric_limits<double>::infinity();
          nearest[rows[q]] = std::sqrt(closest);
          farthest = std::max(farthest, closest);
        }
        if (every_point_found_one || reach >= largest_reach) {
          guess = every_point_found_one ? 1.5 * std::sqrt(farthest) : 0.0;
          break;
        }
        reach = std::min(largest_reach, 2.0 * reach);
      }
    }
  });
  return nearest;
}

}  // namespace vcm::detail
