// src/covariance/voronoi_covariance.cpp — eq. 2.1 for every point, in parallel.
#include "vcm/covariance/voronoi_covariance.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "spatial/spatial_order.h"
#include "vcm/covariance/cell_second_moment.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/voronoi/delaunay_neighbors.h"
#include "vcm/voronoi/voronoi_cell.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace vcm {

namespace {

// Clips the cube [−R,R]³ around p by the bisectors of the given neighbours, nearest first (fewer
// intermediate vertices). Bisectors at distance ≥ √3·R miss the cube.
void clip_by_neighbors(const Points& points, Eigen::Index site, const Eigen::Index* first,
                       const Eigen::Index* last, double offset_radius, ConvexCell& cell) {
  thread_local std::vector<std::pair<double, Eigen::Vector3d>> by_distance;
  by_distance.clear();
  const Eigen::Vector3d p = points.row(site).transpose();
  const double squared_reach = 12.0 * offset_radius * offset_radius;
  for (const Eigen::Index* neighbor = first; neighbor != last; ++neighbor) {
    const Eigen::Vector3d q = points.row(*neighbor).transpose() - p;
    const double squared = q.squaredNorm();
    if (squared < squared_reach) by_distance.emplace_back(squared, q);
  }
  std::sort(by_distance.begin(), by_distance.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  cell.reset_to_cube(offset_radius);
  const double tolerance = 1e-12 * offset_radius;
  for (const auto& [squared, q] : by_distance) cell.clip(q, 0.5 * squared, tolerance);
}

// CGAL's parallel insertion locks cells of a spatial grid; on two hardware threads its waits cost
// more than the second thread gives (measured: 200k icosahedron points 5.2 s with one thread,
// 8.3 s with two; docs/benchmarks.md). It pays from four threads on.
int delaunay_threads(int requested) {
  const int available = requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
  return available >= 4 ? available : 1;
}

}  // namespace

CovarianceList compute_vcm(const Points& points, double offset_radius,
                           const VoronoiCovarianceOptions& options) {
  detail::validate_points(points);
  detail::validate_positive(offset_radius, "offset_radius");
  // V(p) grows as R⁵ (eq. 2.1) and the convolution adds many of them: outside this range R⁵
  // overflows to inf or underflows to 0 (and squared distances to denormals), and NaN follows.
  if (offset_radius < kSmallestOffsetRadius || offset_radius > kLargestOffsetRadius) {
    char message[160];
    std::snprintf(message, sizeof message,
                  "offset_radius must lie within [%g, %g] (V grows as R^5), got %g: rescale the "
                  "coordinates", kSmallestOffsetRadius, kLargestOffsetRadius, offset_radius);
    throw std::invalid_argument(message);
  }
  CovarianceList result(static_cast<std::size_t>(points.rows()));
  const std::vector<std::uint32_t> order = detail::spatial_order(points);  // cache-friendly visits
  if (options.cell_method == CellMethod::Delaunay) {
    const DelaunayNeighbors neighbors = delaunay_neighbors(points, {.threads = delaunay_threads(options.threads)});
    detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t k) {
      thread_local ConvexCell cell;
      const std::size_t i = order[k];
      const Eigen::Index site = neighbors.site_of[i];
      clip_by_neighbors(points, site, neighbors.indices.data() + neighbors.offsets[i],
                        neighbors.indices.data() + neighbors.offsets[i + 1], offset_radius, cell);
      // eq. 2.1, cell centred at p; bit-identical copies share one cell, each gets an equal share.
      result[i] = cell_second_moment(cell, offset_radius) / neighbors.copy_count[i];
    });
    return result;
  }
  const KdTree tree(points);
  detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t k) {
    thread_local ConvexCell cell;
    const std::size_t i = order[k];
    const VoronoiCellReport report = voronoi_cell(tree, static_cast<Eigen::Index>(i), offset_radius, cell);
    // eq. 2.1: V(p) = ∫_{Vor(p) ∩ B(p,R)} (x − p)(x − p)ᵀ dx, with the cell centred at p.
    // Bit-identical copies share one cell; each receives an equal share.
    result[i] = cell_second_moment(cell, offset_radius) / (1.0 + report.duplicate_count);
  });
  return result;
}

}  // namespace vcm
