// src/covariance/voronoi_covariance.cpp — eq. 2.1 for every point, in parallel.
#include "vcm/covariance/voronoi_covariance.h"

#include "common/parallel.h"
#include "covariance/validate_offset_radius.h"
#include "spatial/spatial_order.h"
#include "vcm/covariance/cell_second_moment.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/voronoi/delaunay_neighbors.h"
#include "vcm/voronoi/voronoi_cell.h"
#include "voronoi/delaunay_threads.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <span>
#include <stdexcept>

namespace vcm {

CovarianceList compute_vcm(const Points& points, double offset_radius,
                           const VoronoiCovarianceOptions& options) {
  detail::validate_points(points);
  detail::validate_offset_radius(offset_radius);
  CovarianceList result(static_cast<std::size_t>(points.rows()));
  if (options.cell_method == CellMethod::Delaunay) {
    // Each cell as soon as it is read from its site's star, in the triangulation's (spatially
    // sorted) order.
    const DelaunaySites sites = for_each_voronoi_cell(
        points, {.threads = detail::delaunay_threads(options.threads), .offset_radius = offset_radius},
        [&](Eigen::Index site, int copy_count, const ConvexCell& cell) {
          // eq. 2.1, cell centred at p; bit-identical copies share one cell, each gets an equal share.
          result[static_cast<std::size_t>(site)] = cell_second_moment(cell, offset_radius) / copy_count;
        },
        options.progress);
    for (std::size_t i = 0; i < result.size(); ++i)
      if (sites.site_of[i] != static_cast<Eigen::Index>(i)) result[i] = result[static_cast<std::size_t>(sites.site_of[i])];
    return result;
  }
  const std::vector<std::uint32_t> order = detail::spatial_order(points);  // cache-friendly visits
  const KdTree tree(points);
  detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t k) {
    thread_local ConvexCell cell;
    const std::size_t i = order[k];
    const VoronoiCellReport report = voronoi_cell(points, tree, static_cast<Eigen::Index>(i), offset_radius, cell);
    // eq. 2.1: V(p) = ∫_{Vor(p) ∩ B(p,R)} (x − p)(x − p)ᵀ dx, with the cell centred at p.
    // Bit-identical copies share one cell; each receives an equal share.
    result[i] = cell_second_moment(cell, offset_radius) / (1.0 + report.duplicate_count);
  });
  return result;
}

}  // namespace vcm
