// include/vcm/voronoi/delaunay_neighbors.h — the Delaunay neighbours of every sample of a cloud.
//
// In: a cloud C (#P by 3, any order, bit-identical copies allowed). Out: for every row i, the
// rows of the samples whose bisector with points.row(i) can bound the Voronoi cell Vor_C(p_i),
// i.e. the vertices joined to p_i by an edge of the 3D Delaunay triangulation of C, in compressed
// rows (CSR). A superset of the true Voronoi neighbours (bisector facet of positive area), up to
// facets thinner than a 1e-9 relative perturbation of the sites; with an offset radius R, of those
// whose facet can meet the cube [−R, R]³ around the point (the "Frame"); see delaunay_neighbors().
#pragma once

#include "vcm/types.h"
#include "vcm/voronoi/convex_cell.h"

#include <cstddef>
#include <functional>
#include <span>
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
  /// R > 0: the lists need only bound each cell within the cube [−R, R]³ around its point (a
  /// frame of 8 far vertices is triangulated too, see "Frame" below); 0: every Delaunay neighbour.
  double offset_radius = 0.0;
};

/// Delaunay neighbours of every point, from CGAL's 3D Delaunay triangulation
/// (CGAL::Delaunay_triangulation_3 over Exact_predicates_inexact_constructions_kernel, built in
/// parallel under a spatial lock grid when more than one thread runs) of the sites, perturbed.
///
/// Perturbation: CGAL triangulates each site minus the centre of the bounding box, moved by at
/// most 1e-9 times its distance to the nearest other site, along a direction hashed from its
/// coordinates' bits (so it does not depend on the row order). Why: samples of a smooth surface
/// are nearly degenerate for the 3D predicates (coplanar on a polyhedron's faces, co-spherical on
/// a sphere); CGAL's floating-point filters then fail and it falls back to exact arithmetic, which
/// made the triangulation 4× slower (200k icosahedron samples: 4.3 s against 1.1 s) and its parallel
/// insertion slower than a sequential one. What it costs: every bisector moves by at most 1e-9
/// (relative to the distance between its two sites, since that is at least either site's nearest
/// distance), so the lists are those of a cloud within 1e-9 of C: a neighbour can be missing only
/// if its facet is that thin (or zero), and a listed one that is not a true neighbour only
/// touches or misses the cell. The cells themselves are computed from the exact coordinates
/// (for_each_voronoi_cell, compute_vcm), and the tests hold them to 1e-6 of an independent reference on degenerate clouds
/// (grids, co-spherical, coplanar, duplicates). The perturbed sites are in general position, so the
/// triangulation is unique: independent of insertion order, hence of the thread count.
///
/// Duplicates: rows whose three coordinates compare equal (==, so -0.0 equals 0.0) form one site,
/// represented by its smallest row; only the representative is triangulated. Every copy receives
/// its own copy of the representative's neighbour list (offsets stay strictly consecutive), and no
/// list contains i itself or a copy of i. indices always holds representative rows.
///
/// Degenerate input: a coplanar or collinear cloud is perturbed into a thin 3D one, so the lists
/// are a superset of the 2D Delaunay neighbours within the plane (respectively of the predecessor
/// and successor on the line); the extra ones, joined through flat tetrahedra and the perturbed
/// convex hull, have bisectors that miss the true prism cell or touch it with zero area. A single
/// distinct site gets an empty list. The infinite vertex never appears. Exact co-circular ties (a
/// planar grid) likewise list a subset of the diagonals, whose bisectors only touch the cell.
/// Nearly co-spherical samples (points on a sphere) give many edges through the near-common
/// centre, with facets of tiny area (degrees above 100).
///
/// Frame (options.offset_radius = R > 0): CGAL also triangulates the 8 corners of the cube
/// [−L, L]³ around the centred sites, L = 2E + 2R with E their largest |coordinate|, and the
/// corners are left out of the lists. Every site then lies inside the hull, so no insertion
/// changes the hull or touches the infinite cells, whereas on a closed surface every sample is on
/// the hull of the cloud: the 1M icosahedron cloud triangulates about a fifth faster. What it costs:
/// a Delaunay edge of the cloud whose empty spheres all hold a corner is missing, but a corner is
/// at least √3 (L − E) ≥ 2√3 R from every site, so its bisector with p misses the cube
/// [−R, R]³ around p, and the cube clipped by the listed bisectors is still Vor(p) ∩ cube (the lists
/// are a subset of the frameless ones, never a superset). Without effect when R > 1000 E (the
/// corners would lie far out of scale) or the sites span no extent.
///
/// Cost: the triangulation dominates; one nearest-neighbour query per site sizes the perturbation;
/// the star walk that reads the lists is memory bound. Peak memory: about 0.6-0.75 KB per point (measured at 1M points).
///
/// @param[in] points   #P by 3, one row per point, any order, #P >= 0, all coordinates finite
/// @param[in] options  thread count, offset radius (frame)
/// @return site_of and copy_count (#P each), offsets (#P+1) and indices; each list is sorted ascending
/// @throws std::invalid_argument if a coordinate is not finite, options.threads < 0 or
///         options.offset_radius is negative or not finite
[[nodiscard]] DelaunayNeighbors delaunay_neighbors(const Points& points, const DelaunayOptions& options = {});

/// The sites of for_each_delaunay_star(): DelaunayNeighbors without the lists.
struct DelaunaySites {
  std::vector<Eigen::Index> site_of;  //!< #P: as DelaunayNeighbors::site_of
  std::vector<int> copy_count;        //!< #P: as DelaunayNeighbors::copy_count
};

/// visit(site, copy_count, neighbours): a site's row (the smallest of its copies), how many rows
/// share it, and its list, valid only during the call.
using StarVisitor = std::function<void(Eigen::Index site, int copy_count, std::span<const Eigen::Index> neighbors)>;

/// The lists of delaunay_neighbors() handed to `visit` one site at a time, from the same
/// triangulation, instead of being stored: for a consumer that needs each list once (compute_vcm
/// clips each cell as its list is read), this skips the pass over the cells that counts the
/// degrees, the #P-row index array (8 bytes per neighbour, about 85 MB at 1M points), and reading
/// it back. visit is called once per distinct site (not per copy), in parallel, in no set order,
/// with the list that delaunay_neighbors(points, options) gives that site's row (sorted ascending).
/// progress(done, total) counts sites, from the calling thread.
/// @throws as delaunay_neighbors(), and whatever visit throws
DelaunaySites for_each_delaunay_star(const Points& points, const DelaunayOptions& options, const StarVisitor& visit,
                                     const ProgressCallback& progress = nullptr);

/// visit(site, copy_count, cell): as StarVisitor, with the site's Voronoi cell instead of its list.
using CellVisitor = std::function<void(Eigen::Index site, int copy_count, const ConvexCell& cell)>;

/// The Voronoi cell of every distinct site, from the same triangulation as for_each_delaunay_star,
/// handed to `visit` in parallel, in no set order (`cell` valid only during the call), centred at
/// the site: a convex polytope whose intersection with the ball B(0, R), R = options.offset_radius
/// > 0, is Vor(p) ∩ B(p, R) − p, computed from the cloud's exact coordinates. Where the frame holds
/// (see delaunay_neighbors()) it is the whole cell, its vertices the circumcentres of the
/// tetrahedra around the site (cut to the cube [−R, R]³ where they reach beyond its corners);
/// where a tetrahedron there is nearly flat or holds a frame corner, a circumcentre lies beyond
/// 1000 R, or there is no frame, it is the cube clipped by the bisectors of the site's list (the
/// two agree within 1e-12 of the cell's second moment, tested; see src/voronoi/star_cell.h). progress(done, total) counts sites, from the calling thread.
/// @throws as delaunay_neighbors(), std::invalid_argument if options.offset_radius is not > 0,
///         and whatever visit throws
DelaunaySites for_each_voronoi_cell(const Points& points, const DelaunayOptions& options, const CellVisitor& visit,
                                    const ProgressCallback& progress = nullptr);

}  // namespace vcm
