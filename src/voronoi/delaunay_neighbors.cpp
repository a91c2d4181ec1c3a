// src/voronoi/delaunay_neighbors.cpp — see include/vcm/voronoi/delaunay_neighbors.h.
//
// Steps: (1) group bit-identical rows by a lexicographic sort; (2) triangulate the representatives,
// centred and perturbed by 1e-9 of their nearest-neighbour distance (see the header), with CGAL
// (parallel insertion with a spatial lock grid when more than one thread runs), inside a frame of
// 8 far corners when an offset radius is given (the header's "Frame"; corners have negative info);
// (3) count every vertex's neighbours from the cells (Euler), then walk the stars in parallel and
// write each list straight to its row; (4) copy the lists of duplicated sites to their copies.
// for_each_delaunay_star runs (1) and (2), then hands each star's list to its visitor instead of
// (3) and (4).
#include "vcm/voronoi/delaunay_neighbors.h"

#include "common/coordinate_hash.h"
#include "common/parallel.h"
#include "common/copy_groups.h"
#include "common/validate.h"
#include "spatial/nearest_other_distances.h"
#include "voronoi/address_map.h"
#include "voronoi/clip_by_neighbors.h"
#include "voronoi/star_cell.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/scalable_allocator.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <span>
#include <string>
#include <utility>

namespace vcm {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<Eigen::Index, Kernel>;  // info = row
using CellBase = CGAL::Delaunay_triangulation_cell_base_3<Kernel>;
#ifdef CGAL_LINKED_WITH_TBB
using ConcurrencyTag = CGAL::Parallel_tag;
#else
using ConcurrencyTag = CGAL::Sequential_tag;
#endif
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase, ConcurrencyTag>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using VertexHandle = Delaunay::Vertex_handle;
using CellHandle = Delaunay::Cell_handle;

constexpr int kLockGridCellsPerAxis = 50;  // CGAL's examples use 50; 125k locks for any cloud size

// Step 1 output: the sites, one per group of rows with equal coordinates (common/copy_groups.h),
// and the smallest row of each group, in row order.
struct Sites : detail::CopyGroups {
  std::vector<Eigen::Index> representatives;
  // What CGAL triangulated: the sites minus `centre` (perturbed), inside the frame if `framed`.
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  bool framed = false;
};

Sites group_duplicates(const Points& points) {
  Sites sites;
  static_cast<detail::CopyGroups&>(sites) = detail::copy_groups(points);
  // The representatives are the rows that are their own site, taken in row order: callers pass
  // spatially ordered rows (vcm::estimate sorts them), and the sites' nearest-neighbour queries then
  // read neighbouring memory (1M points: 0.6 s against 0.9 s in input order). CGAL sorts its input itself, and the
  // triangulation of sites in general position is unique.
  for (std::size_t row = 0; row < sites.site_of.size(); ++row)
    if (sites.site_of[row] == static_cast<Eigen::Index>(row)) sites.representatives.push_back(static_cast<Eigen::Index>(row));
  return sites;
}

// A number in [−1, 1) that depends only on the bits of (x, y, z) and on the axis: the direction of
// a site's perturbation, the same whatever the row order.
double coordinate_hash(const Eigen::RowVector3d& point, int axis) {
  return static_cast<double>(detail::coordinate_hash(point, static_cast<std::uint64_t>(axis)) >> 11) * 0x1.0p-52 - 1.0;
}

// The positions CGAL triangulates (see delaunay_neighbors() in the header): each site minus the
// centre of the bounding box, plus kRelativePerturbation times its distance to the nearest other
// site along a coordinate-hashed direction.
constexpr double kRelativePerturbation = 1e-9;

std::vector<std::pair<Kernel::Point_3, Eigen::Index>> perturbed_sites(const Points& points,
                                                                      const std::vector<Eigen::Index>& representatives,
                                                                      Eigen::RowVector3d& centre) {
  const std::size_t site_count = representatives.size();
  Points sites(static_cast<Eigen::Index>(site_count), 3);
  for (std::size_t k = 0; k < site_count; ++k) sites.row(static_cast<Eigen::Index>(k)) = points.row(representatives[k]);
  const std::vector<double> nearest_distance = detail::nearest_other_distances(sites);
  centre = site_count > 0 ? Eigen::RowVector3d(0.5 * (sites.colwise().minCoeff() + sites.colwise().maxCoeff()))
                          : Eigen::RowVector3d::Zero();
  std::vector<std::pair<Kernel::Point_3, Eigen::Index>> input(site_count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, site_count, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Eigen::RowVector3d site = sites.row(static_cast<Eigen::Index>(k));
      const double size = std::isfinite(nearest_distance[k]) ? kRelativePerturbation * nearest_distance[k] : 0.0;
      Eigen::RowVector3d moved = site - centre;
      for (int axis = 0; axis < 3; ++axis) moved[axis] += size * coordinate_hash(site, axis);
      input[k] = {Kernel::Point_3(moved[0], moved[1], moved[2]), representatives[k]};
    }
  });
  return input;
}

#ifdef CGAL_LINKED_WITH_TBB
// The lock grid needs a box of positive, finite extent on every axis (CGAL divides by it): a flat
// axis gets the largest extent, and an unusable box (single point, overflow) disables the grid.
std::unique_ptr<Delaunay::Lock_data_structure> make_lock_grid(const std::vector<std::pair<Kernel::Point_3, Eigen::Index>>& sites) {
  if (sites.empty()) return nullptr;
  CGAL::Bbox_3 box = sites.front().first.bbox();
  for (const auto& site : sites) box += site.first.bbox();
  const Eigen::RowVector3d low(box.xmin(), box.ymin(), box.zmin());
  const Eigen::RowVector3d high(box.xmax(), box.ymax(), box.zmax());
  const double largest = (high - low).maxCoeff();
  if (!(largest > 0.0) || !std::isfinite(largest)) return nullptr;
  Eigen::RowVector3d box_low = low, box_high = high;
  for (int k = 0; k < 3; ++k) {
    if (high[k] - low[k] < 1e-3 * largest) {
      const double center = 0.5 * (low[k] + high[k]);
      box_low[k] = center - 0.5 * largest;
      box_high[k] = center + 0.5 * largest;
    }
  }
  return std::make_unique<Delaunay::Lock_data_structure>(
      CGAL::Bbox_3(box_low[0], box_low[1], box_low[2], box_high[0], box_high[1], box_high[2]),
      kLockGridCellsPerAxis);
}
#endif

// The frame (header, "Frame"): the corners of [−L, L]³, L = 2E + 2R, E the sites' largest
// |coordinate| (they are centred), or none when R is 0, the sites span nothing, or R > 1000 E.
constexpr double kLargestFrameRatio = 1000.0;

std::vector<Kernel::Point_3> frame_corners(const std::vector<std::pair<Kernel::Point_3, Eigen::Index>>& sites,
                                           double offset_radius) {
  double extent = 0.0;
  for (const auto& site : sites)
    for (int axis = 0; axis < 3; ++axis) extent = std::max(extent, std::abs(site.first[axis]));
  if (!(offset_radius > 0.0) || !(extent > 0.0) || offset_radius > kLargestFrameRatio * extent) return {};
  const double half_side = 2.0 * extent + 2.0 * offset_radius;
  std::vector<Kernel::Point_3> corners;
  for (int k = 0; k < 8; ++k)
    corners.emplace_back(k & 1 ? half_side : -half_side, k & 2 ? half_side : -half_side, k & 4 ? half_side : -half_side);
  return corners;
}

// A vertex that stands for a point of the cloud: finite, and not a corner of the frame.
bool is_site(const Delaunay& triangulation, VertexHandle v) {
  return !triangulation.is_infinite(v) && v->info() >= 0;
}

// Per-thread scratch of the star walk.
struct StarScratch {
  detail::AddressMap cells_seen, vertices_seen;
  std::vector<CellHandle> pending;
};

// Step 3, dimension 3: the neighbours of v are the other vertices of its incident cells (infinite
// cells included when v is on the hull). A breadth-first walk over those cells, from cell to cell
// across the three faces that contain v, visits each once; breadth first, a cell is read several
// steps after its prefetch (star walk at 1M: 0.84-0.87 s, depth first 0.88-0.92 s).
// Only neighbor()/vertex() reads, so many threads may walk at once (CGAL's incident_cells marks
// cells and is not thread safe).
void finite_star_3(const Delaunay& triangulation, VertexHandle v, StarScratch& scratch,
                   std::vector<Eigen::Index>& neighbors) {
  scratch.cells_seen.clear();
  scratch.vertices_seen.clear();
  scratch.pending.clear();
  scratch.pending.push_back(v->cell());
  scratch.cells_seen.insert(&*v->cell());
  for (std::size_t next_pending = 0; next_pending < scratch.pending.size(); ++next_pending) {
    const CellHandle cell = scratch.pending[next_pending];
    const int v_in_cell = cell->index(v);
    for (int j = 0; j < 4; ++j) {
      if (j == v_in_cell) continue;
      const VertexHandle x = cell->vertex(j);
      if (scratch.vertices_seen.insert(&*x).second && is_site(triangulation, x)) neighbors.push_back(x->info());
      // The face opposite x contains v: its other cell is incident to v too.
      const CellHandle next = cell->neighbor(j);
      if (scratch.cells_seen.insert(&*next).second) {
        // The walk is bound by memory latency (cells are scattered in memory): start loading
        // the cell now, it is read once the cells queued before it are done.
        __builtin_prefetch(&*next);
        scratch.pending.push_back(next);
      }
    }
  }
}

// Step 3, dimension <= 2: CGAL's thread-safe adjacency (face circulator in dimension 2, the two
// ends in dimension 1, nothing but the infinite vertex in dimension 0).
void finite_star_low_dimension(const Delaunay& triangulation, VertexHandle v,
                               std::vector<VertexHandle>& adjacent, std::vector<Eigen::Index>& neighbors) {
  adjacent.clear();
  triangulation.adjacent_vertices_threadsafe(v, std::back_inserter(adjacent));
  for (const VertexHandle w : adjacent)
    if (is_site(triangulation, w)) neighbors.push_back(w->info());
}

// Step 3a: the number of site neighbours of every vertex, from one pass over the cells. The
// link of a vertex in a triangulation of dimension d (infinite cells included) is a (d−1)-sphere
// triangulated by its c incident cells: d = 1 and d = 2 give c link vertices; d = 3 gives, by
// Euler's formula V − E + F = 2 with F = c and 2E = 3F, V = 2 + c/2. A vertex of an infinite cell
// has the infinite vertex among those, and each frame corner of its cells is one more link vertex
// that is not a site (a bit per corner, so each counts once). Indexed by row.
std::vector<std::uint32_t> site_degrees(const Delaunay& triangulation, std::size_t row_count) {
  std::vector<std::uint32_t> incident(row_count, 0);
  std::vector<std::uint8_t> on_hull(row_count, 0), corners_seen(row_count, 0);
  const int dimension = triangulation.dimension();
  if (dimension < 1) return incident;
  const Tds& tds = triangulation.tds();
  for (auto cell = tds.raw_cells_begin(); cell != tds.raw_cells_end(); ++cell) {
    bool infinite = false;
    std::uint8_t corners = 0;
    for (int j = 0; j <= dimension; ++j) {
      const VertexHandle v = cell->vertex(j);
      if (triangulation.is_infinite(v))
        infinite = true;
      else if (v->info() < 0)
        corners |= static_cast<std::uint8_t>(1u << (-1 - v->info()));
    }
    for (int j = 0; j <= dimension; ++j) {
      const VertexHandle v = cell->vertex(j);
      if (!is_site(triangulation, v)) continue;
      const auto row = static_cast<std::size_t>(v->info());
      ++incident[row];
      on_hull[row] |= static_cast<std::uint8_t>(infinite);
      corners_seen[row] |= corners;
    }
  }
  for (std::size_t row = 0; row < row_count; ++row) {
    if (incident[row] == 0) continue;  // not a vertex (a copy) or dimension 0
    const std::uint32_t link_size = dimension == 3 ? 2 + incident[row] / 2 : incident[row];
    incident[row] = link_size - on_hull[row] - static_cast<std::uint32_t>(std::popcount(corners_seen[row]));
  }
  return incident;
}

// Steps 1 and 2, then with_triangulation(triangulation, sites) inside the same task arena (CGAL's
// parallel insertion and whatever the caller runs on the result use the same threads).
template <class WithTriangulation>
void triangulate_sites(const Points& points, const DelaunayOptions& options, WithTriangulation&& with_triangulation) {
  detail::validate_points(points, 0);
  detail::check_threads(options.threads);
  if (!(options.offset_radius >= 0.0 && std::isfinite(options.offset_radius)))
    throw std::invalid_argument("offset_radius must be >= 0 and finite, got " + std::to_string(options.offset_radius));
  const int concurrency = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();

  tbb::task_arena arena(concurrency);
  arena.execute([&] {
    // (1) One site per group of equal rows.
    Sites sites = group_duplicates(points);
    const std::size_t site_count = sites.representatives.size();

    // (2) Range insertion of (point, row) pairs: CGAL spatially sorts them, then inserts the first
    // ones (until dimension 3) sequentially and the rest in parallel under the lock grid.
    std::vector<std::pair<Kernel::Point_3, Eigen::Index>> input = perturbed_sites(points, sites.representatives, sites.centre);
#ifdef CGAL_LINKED_WITH_TBB
    const std::unique_ptr<Delaunay::Lock_data_structure> lock_grid = concurrency > 1 ? make_lock_grid(input) : nullptr;
    Delaunay triangulation(Kernel(), lock_grid.get());  // no lock grid: sequential insertion
#else
    Delaunay triangulation;
#endif
    // The frame first, so that every site is inserted inside the hull.
    const std::vector<Kernel::Point_3> corners = frame_corners(input, options.offset_radius);
    VertexHandle corner_hint;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      corner_hint = triangulation.insert(corners[k], corner_hint);
      corner_hint->info() = -1 - static_cast<Eigen::Index>(k);
    }
    triangulation.insert(input.begin(), input.end());
    std::size_t frame_size = corners.size();
    if (triangulation.number_of_vertices() != site_count + frame_size) {
      // Centring rounded distinct sites onto one point (sites far closer than the rounding of the
      // subtraction, e.g. 1e-20 apart near 0 in a box reaching 2e6): triangulate the exact
      // coordinates instead, sequentially, as before the perturbation (slower, same lists), and
      // without the frame (a superset of the lists with it).
      input.clear();
      for (const Eigen::Index row : sites.representatives)
        input.emplace_back(Kernel::Point_3(points(row, 0), points(row, 1), points(row, 2)), row);
      Delaunay exact;
      exact.insert(input.begin(), input.end());
      triangulation.swap(exact);
      frame_size = 0;
      sites.centre.setZero();
    }
    sites.framed = frame_size > 0;
    input = {};
    sites.representatives = {};
    if (triangulation.number_of_vertices() != site_count + frame_size)
      throw std::logic_error("delaunay_neighbors: CGAL kept " + std::to_string(triangulation.number_of_vertices()) +
                             " of " + std::to_string(site_count) + " distinct sites");
    with_triangulation(static_cast<const Delaunay&>(triangulation), sites);
  });
#ifdef CGAL_LINKED_WITH_TBB
  // The parallel triangulation's cells came from TBB's scalable allocator, which keeps freed
  // blocks for reuse; nothing after this stage allocates from it, so hand them back to the system
  // (1M points: about 50-80 MB of resident memory through every later stage).
  scalable_allocation_command(TBBMALLOC_CLEAN_ALL_BUFFERS, nullptr);
#endif
}

// The site vertices (not the frame's corners), in storage order: close to CGAL's spatially sorted
// insertion order, so that consecutive stars share cells in cache.
std::vector<VertexHandle> site_vertices(const Delaunay& triangulation) {
  std::vector<VertexHandle> vertices;
  vertices.reserve(triangulation.number_of_vertices());
  for (auto it = triangulation.finite_vertices_begin(); it != triangulation.finite_vertices_end(); ++it)
    if (it->info() >= 0) vertices.push_back(it);
  return vertices;
}

// Step 3b's walk for one vertex: its site neighbours' rows, sorted ascending. The thread's
// scratch is looked up once per range of vertices, not per vertex: TBB's thread-specific lookups
// are otherwise a visible share of the walk.
struct StarScratchSet {
  tbb::enumerable_thread_specific<StarScratch> star;
  tbb::enumerable_thread_specific<std::vector<VertexHandle>> adjacent;
  tbb::enumerable_thread_specific<std::vector<Eigen::Index>> list;
};

class StarWalker {
 public:
  StarWalker(const Delaunay& triangulation, StarScratchSet& scratch)
      : triangulation_(triangulation),
        full_dimension_(triangulation.dimension() == 3),
        star_(scratch.star.local()),
        adjacent_(scratch.adjacent.local()),
        list_(scratch.list.local()) {}

  const std::vector<Eigen::Index>& neighbors_of(VertexHandle v) {
    list_.clear();
    if (full_dimension_)
      finite_star_3(triangulation_, v, star_, list_);
    else
      finite_star_low_dimension(triangulation_, v, adjacent_, list_);
    std::sort(list_.begin(), list_.end());
    return list_;
  }

 private:
  const Delaunay& triangulation_;
  bool full_dimension_;
  StarScratch& star_;
  std::vector<VertexHandle>& adjacent_;
  std::vector<Eigen::Index>& list_;
};

}  // namespace

DelaunayNeighbors delaunay_neighbors(const Points& points, const DelaunayOptions& options) {
  const std::size_t row_count = static_cast<std::size_t>(points.rows());
  DelaunayNeighbors result;
  triangulate_sites(points, options, [&](const Delaunay& triangulation, Sites& sites) {
    // (3a) Degrees give the offsets, so lists go straight to their rows.
    const std::vector<std::uint32_t> degree = site_degrees(triangulation, row_count);
    result.offsets.resize(row_count + 1);
    result.offsets[0] = 0;
    for (std::size_t i = 0; i < row_count; ++i)
      result.offsets[i + 1] = result.offsets[i] + degree[static_cast<std::size_t>(sites.site_of[i])];
    result.indices.resize(result.offsets[row_count]);

    // (3b) Star of every vertex.
    const std::vector<VertexHandle> vertices = site_vertices(triangulation);
    StarScratchSet scratch;
    std::atomic<bool> degree_mismatch{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 512),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        StarWalker walker(triangulation, scratch);
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const std::vector<Eigen::Index>& list = walker.neighbors_of(vertices[k]);
                          const auto row = static_cast<std::size_t>(vertices[k]->info());
                          if (list.size() != degree[row]) {
                            degree_mismatch = true;
                            continue;
                          }
                          std::copy(list.begin(), list.end(),
                                    result.indices.begin() + static_cast<std::ptrdiff_t>(result.offsets[row]));
                        }
                      });
    if (degree_mismatch)
      throw std::logic_error("delaunay_neighbors: a star walk disagrees with the cell count (invalid triangulation)");

    // (4) Copies receive a copy of their representative's list.
    if (sites.has_copies)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, row_count, 4096),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                            const auto site = static_cast<std::size_t>(sites.site_of[i]);
                            if (site == i) continue;
                            const auto source = result.indices.begin() + static_cast<std::ptrdiff_t>(result.offsets[site]);
                            std::copy(source, source + static_cast<std::ptrdiff_t>(degree[site]),
                                      result.indices.begin() + static_cast<std::ptrdiff_t>(result.offsets[i]));
                          }
                        });
    result.site_of = std::move(sites.site_of);
    result.copy_count = std::move(sites.copy_count);
  });
  return result;
}

DelaunaySites for_each_delaunay_star(const Points& points, const DelaunayOptions& options, const StarVisitor& visit,
                                     const ProgressCallback& progress) {
  DelaunaySites result;
  triangulate_sites(points, options, [&](const Delaunay& triangulation, Sites& sites) {
    const std::vector<VertexHandle> vertices = site_vertices(triangulation);
    StarScratchSet scratch;
    detail::ProgressReporter reporter(progress, vertices.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
      StarWalker walker(triangulation, scratch);
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        const std::vector<Eigen::Index>& list = walker.neighbors_of(vertices[k]);
        const Eigen::Index site = vertices[k]->info();
        visit(site, sites.copy_count[static_cast<std::size_t>(site)], std::span<const Eigen::Index>(list));
      }
      reporter.add(range.size());
    });
    reporter.finish();
    result.site_of = std::move(sites.site_of);
    result.copy_count = std::move(sites.copy_count);
  });
  return result;
}

DelaunaySites for_each_voronoi_cell(const Points& points, const DelaunayOptions& options, const CellVisitor& visit,
                                    const ProgressCallback& progress) {
  if (!(options.offset_radius > 0.0))
    throw std::invalid_argument("for_each_voronoi_cell: offset_radius must be > 0, got " + std::to_string(options.offset_radius));
  DelaunaySites result;
  triangulate_sites(points, options, [&](const Delaunay& triangulation, Sites& sites) {
    // Inside the frame every tetrahedron around a site is finite and the cells are bounded, so
    // the stars can be read as cells (voronoi/star_cell.h); elsewhere every cell is clipped.
    const bool read_stars = sites.framed && triangulation.dimension() == 3;
    const std::vector<VertexHandle> vertices = site_vertices(triangulation);
    StarScratchSet scratch;
    tbb::enumerable_thread_specific<detail::StarCellScratch<Delaunay>> star_cell_scratch;
    detail::ProgressReporter reporter(progress, vertices.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
      StarWalker walker(triangulation, scratch);
      detail::StarCellScratch<Delaunay>& star_scratch = star_cell_scratch.local();
      thread_local ConvexCell cell;
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        const VertexHandle v = vertices[k];
        const Eigen::Index site = v->info();
        const Eigen::Vector3d p = points.row(site).transpose();
        // Exact coordinates relative to p: the cloud's for sites, the triangulated ones moved
        // back by the centre for the frame's corners (whose bisectors lie beyond the cube).
        const auto relative = [&](VertexHandle w) -> Eigen::Vector3d {
          if (w->info() >= 0) return points.row(w->info()).transpose() - p;
          const Kernel::Point_3& corner = w->point();
          return Eigen::Vector3d(corner.x() + sites.centre[0], corner.y() + sites.centre[1], corner.z() + sites.centre[2]) - p;
        };
        if (!read_stars || !detail::read_star_cell(triangulation, v, relative, options.offset_radius, star_scratch, cell)) {
          const std::vector<Eigen::Index>& list = walker.neighbors_of(v);
          detail::clip_by_neighbors(points, site, list.data(), list.data() + list.size(), options.offset_radius, cell);
        }
        visit(site, sites.copy_count[static_cast<std::size_t>(site)], cell);
      }
      reporter.add(range.size());
    });
    reporter.finish();
    result.site_of = std::move(sites.site_of);
    result.copy_count = std::move(sites.copy_count);
  });
  return result;
}

}  // namespace vcm
