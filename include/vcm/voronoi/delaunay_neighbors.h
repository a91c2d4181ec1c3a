// include/vcm/voronoi/delaunay_neighbors.h — the Delaunay neighbours of every sample of a cloud.
//
// In: a cloud C (#P by 3, any order, bit-identical copies allowed). Out: for every row i, the
// rows of the samples whose bisector with points.row(i) can bound the Voronoi cell Vor_C(p_i),
// i.e. the vertices joined to p_i by an edge of the 3D Delaunay triangulation of C, in compressed
// rows (CSR). A superset of the true Voronoi neighbours (bisector facet of positive area) that is
// exact in general position; see delaunay_neighbors() for degenerate input.
#pragma once

#include "vcm/types.h"

#include <cstddef>
#include <vector>

namespace vcm {

/// Delaunay adjacency of a cloud in compressed rows, over the points' rows.
struct DelaunayNeighbors {
  std::vector<Eigen::Index> site_of;  //!< #P: the row that represents point i's site (bit-identical copies share the smallest row)
  std::vector<int> copy_count;        //!< #P: how many rows share point i's site (1 = unique)
  std::vector<std::size_t> offsets;   //!< #P+1: neighbours of point i are indices[offsets[i] .. offsets[i+1])
  std::vector<Eigen::Index> indices;  //!< rows of the representative points of the Delaunay neighbours (never a copy of i, never i)
};

/// Options of delaunay_neighbors(); the defaults live here and nowhere else.
struct DelaunayOptions {
  int threads = 0;  //!< 0 = all cores; the result is identical for every thread count
};

/// Delaunay neighbours of every point, from CGAL's 3D Delaunay triangulation
/// (CGAL::Delaunay_triangulation_3 over Exact_predicates_inexact_constructions_kernel, built in
/// parallel under a spatial lock grid when more than one thread runs). Coordinates are used as
/// given: the predicates are exact, so the triangulation is exact for any translation or scale,
/// and CGAL's symbolic perturbation makes it unique even for co-spherical input (independent of
/// insertion order, hence of the thread count).
///
/// Duplicates: rows whose three coordinates compare equal (==, so -0.0 equals 0.0) form one site,
/// represented by its smallest row; only the representative is triangulated. Every copy receives
/// its own copy of the representative's neighbour list (offsets stay strictly consecutive), and no
/// list contains i itself or a copy of i. indices always holds representative rows.
///
/// Degenerate input: with all points coplanar the triangulation has dimension 2 and the lists are
/// the 2D Delaunay neighbours within the plane (the 3D cell is the prism over the 2D cell, so they
/// are still exact); with all points collinear (dimension 1) each point gets its predecessor and
/// successor along the line; a single distinct site (dimension 0) gets an empty list. The infinite
/// vertex never appears. Exact co-circular/co-spherical ties (a planar grid) give extra edges
/// whose bisector only touches the cell (facet of zero area): a superset of the true Voronoi
/// neighbours, each of which touches the cell. Nearly co-spherical samples (points on a sphere)
/// give many edges through the near-common centre, with facets of tiny area (degrees above 100).
///
/// Cost: the triangulation dominates (about 75%); the star walk that reads the lists is memory
/// bound. Samples of a smooth surface are near-degenerate for the 3D predicates (co-spherical on
/// a sphere, coplanar on a polyhedron's faces), so CGAL falls back to exact arithmetic more often
/// than for volume samples. Peak memory: about 0.6-0.75 KB per point (measured at 1M points).
///
/// @param[in] points   #P by 3, one row per point, any order, #P >= 0, all coordinates finite
/// @param[in] options  thread count
/// @return site_of and copy_count (#P each), offsets (#P+1) and indices; each list is sorted ascending
/// @throws std::invalid_argument if a coordinate is not finite or options.threads < 0
[[nodiscard]] DelaunayNeighbors delaunay_neighbors(const Points& points, const DelaunayOptions& options = {});

}  // namespace vcm
