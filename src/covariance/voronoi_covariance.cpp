// src/covariance/voronoi_covariance.cpp — eq. 2.1 for every point, in parallel.
#include "vcm/covariance/voronoi_covariance.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "vcm/covariance/cell_second_moment.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/voronoi/voronoi_cell.h"

namespace vcm {

CovarianceList compute_vcm(const Points& points, double offset_radius,
                           const VoronoiCovarianceOptions& options) {
  detail::validate_points(points);
  detail::validate_positive(offset_radius, "offset_radius");
  const KdTree tree(points);
  CovarianceList result(static_cast<std::size_t>(points.rows()));
  detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t i) {
    thread_local ConvexCell cell;
    const VoronoiCellReport report = voronoi_cell(tree, static_cast<Eigen::Index>(i), offset_radius, cell);
    // eq. 2.1: V(p) = ∫_{Vor(p) ∩ B(p,R)} (x − p)(x − p)ᵀ dx, with the cell centred at p.
    // Bit-identical copies share one cell; each receives an equal share.
    result[i] = cell_second_moment(cell, offset_radius) / (1.0 + report.duplicate_count);
  });
  return result;
}

}  // namespace vcm
