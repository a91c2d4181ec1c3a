// include/vcm/voronoi/voronoi_cell.h — the certified Voronoi cell of one sample, within a cube.
//
// In: a kd-tree over the cloud C, the row of the site p, the offset radius R. Out: the ConvexCell
// Vor_C(p) ∩ [−R, R]³ in coordinates centred at p (p = 0), which contains Vor_C(p) ∩ B(p,R).
#pragma once

#include "vcm/spatial/kd_tree.h"
#include "vcm/voronoi/convex_cell.h"

namespace vcm {

/// Options of voronoi_cell(); the defaults live here and nowhere else.
struct VoronoiCellOptions {
  int initial_neighbor_count = 20;  //!< nearest samples clipped before certification starts
  int max_clips = 100000;           //!< safety bound; exceeded means a bug (std::logic_error)
};

/// What voronoi_cell() did, for tests and benchmarks.
struct VoronoiCellReport {
  int duplicate_count = 0;  //!< other samples bit-identical to p (the site is shared by 1 + this)
  int clip_count = 0;       //!< bisectors that cut the cell
  int certificate_queries = 0;  //!< nearest-neighbour queries spent on certification
};

/// Builds Vor_C(p) ∩ [−R, R]³ (docs/method.md "The Voronoi cell, exact for any R", paper §2.1): clip the
/// cube by the bisectors of the nearest samples, then certify: for every vertex v, the nearest sample to p + v must be no
/// closer than p (to 1e-10 relative); a vertex that fails names the sample whose bisector is
/// clipped next, and only new vertices are re-checked. When every vertex passes, the cell is
/// exact — whatever R is and however many samples lie within 2R. Bit-identical copies of p are
/// skipped (they share p's cell) and counted in the report.
///
/// @param[in]  points         the cloud C, #P by 3
/// @param[in]  tree           kd-tree over `points`
/// @param[in]  site           row of p in `points`
/// @param[in]  offset_radius  R > 0: the cube's half side
/// @param[out] cell           the cell, coordinates centred at p
/// @param[in]  options        neighbour count, safety bound
/// @return what was done (duplicates, clips, queries)
VoronoiCellReport voronoi_cell(const Points& points, const KdTree& tree, Eigen::Index site, double offset_radius,
                               ConvexCell& cell, const VoronoiCellOptions& options = {});

}  // namespace vcm
