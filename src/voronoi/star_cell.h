// src/voronoi/star_cell.h — Vor(p) read from the Delaunay star of p (internal).
//
// In: a 3D Delaunay triangulation (CGAL, src/voronoi/delaunay_neighbors.cpp) and one of its
// vertices v, standing for the sample p; `relative(w)`, the exact position of any finite vertex w
// minus p (the cloud's own coordinates, not the perturbed ones that CGAL triangulated); R.
// Out: `cell`, centred at p: the Voronoi cell of p, its vertices the circumcentres of the
// tetrahedra around v, its faces the bisectors of the Delaunay edges at v, each face's loop the
// tetrahedra around that edge in turn; cut to the cube [−R, R]³ where a vertex lies beyond the
// cube's corners. Returns false (the cell is then unspecified) where that construction would not
// be accurate or not local, and the caller clips the cube by the neighbours' bisectors instead
// (clip_by_neighbors.h): a tetrahedron around v that is infinite, holds a frame corner, is nearly
// flat, or has its circumcentre farther than kFarthestVertex · R from p (1M noisy icosahedron at
// the default radii: 1.9% of the cells).
//
// Why it equals the clipped cube within rounding: the perturbed triangulation's combinatorics are
// those of the exact sites wherever no tetrahedron around v is within the perturbation (1e-9 of a
// spacing) of being flat; the quality bound below is 1e4 times that, and above it a circumcentre
// solves a 3 × 3 system of condition < 1e5, so it is accurate to ~1e-11 of the cell. The 1M noisy
// icosahedron's estimates agree with the clipping construction's within 1e-12 of each column's
// scale (directions up to sign).
// Why the frame's corners are left out: a cell that reaches them depends, through its far
// vertices' rounding, on where the frame is, which a tile of the cloud puts elsewhere.
// Determinism: the faces come in the order of their neighbours' rows, each loop from its
// tetrahedron of smallest key, each circumcentre from its corners in row order, so the cell's
// bits do not depend on how CGAL stored the star (which depends on the threads that built it),
// except by the summation order where a cube plane meets a vertex (see the cube's clips below).
// Why it pays: one circumcentre per tetrahedron of the star, against a clip of the whole cell by
// every neighbour's bisector (about 14, each rewriting the cell's ~20 vertices).
#pragma once

#include "vcm/voronoi/convex_cell.h"
#include "voronoi/address_map.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace vcm::detail {

// |det(a, b, c)| / (|a| |b| |c|), the sine-like quality of a tetrahedron seen from p, below which
// the star is not read (1M noisy icosahedron: 0.0005% of the cells have such a tetrahedron).
inline constexpr double kFlattestTetrahedron = 1e-5;
// A circumcentre beyond this many R (none on the 1M noisy icosahedron, whose largest is 316 R)
// sends the cell to the clipping construction: cutting it off the cube would cost digits.
inline constexpr double kFarthestVertex = 1000.0;
// The vertex v itself among a tetrahedron's corners.
inline constexpr std::uint32_t kSelf = 0xFFFFFFFFu;

template <class Triangulation>
struct StarCellScratch {
  AddressMap cell_index;   // tetrahedron → its circumcentre's index
  AddressMap neighbor_index;  // neighbour vertex → its index in order of discovery
  std::vector<typename Triangulation::Cell_handle> tetrahedra;
  // Per tetrahedron, by CGAL's vertex index j: the neighbour at j (kSelf at v) and the index of the
  // tetrahedron across the face opposite j, so that the loops walk these arrays, not CGAL's cells.
  struct Tetrahedron {
    std::array<std::uint32_t, 4> corner, across;
  };
  std::vector<Tetrahedron> around;
  std::vector<std::uint32_t> first_tetrahedron;  // per neighbour, a tetrahedron that holds it
  std::vector<Eigen::Vector3d> neighbor_offsets;  // relative(neighbour), in order of discovery, each read once
  std::vector<std::array<Eigen::Index, 3>> tetrahedron_keys;  // per tetrahedron, its other vertices' infos, sorted
  std::vector<std::pair<Eigen::Index, std::uint32_t>> face_order;  // (info, index) of the neighbours, by info
  std::vector<Eigen::Vector3d> vertices;
  std::vector<CellFace> faces;
  std::vector<std::uint32_t> loops;

  void clear() {
    cell_index.clear();
    neighbor_index.clear();
    tetrahedra.clear();
    around.clear();
    first_tetrahedron.clear();
    neighbor_offsets.clear();
    tetrahedron_keys.clear();
    face_order.clear();
    vertices.clear();
    faces.clear();
    loops.clear();
  }
};

// The two indices of a tetrahedron other than i and j, in the order (x, y) that makes (i, j, x, y)
// an even permutation of (0, 1, 2, 3): CGAL's cells are positively oriented, so p, w, x, y then are
// too, and the tetrahedra around the edge pw taken from x towards y turn counter-clockwise about
// w − p (the face's outward normal), as a ConvexCell loop must.
inline void others_in_even_order(int i, int j, int& x, int& y) {
  int rest[2], count = 0;
  for (int k = 0; k < 4; ++k)
    if (k != i && k != j) rest[count++] = k;
  x = rest[0];
  y = rest[1];
  const int order[4] = {i, j, x, y};
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += order[a] > order[b];
  if (inversions % 2 != 0) std::swap(x, y);
}

template <class Triangulation, class RelativePosition>
bool read_star_cell(const Triangulation& triangulation, typename Triangulation::Vertex_handle v,
                    const RelativePosition& relative, double offset_radius, StarCellScratch<Triangulation>& scratch,
                    ConvexCell& cell) {
  using CellHandle = typename Triangulation::Cell_handle;
  using VertexHandle = typename Triangulation::Vertex_handle;
  scratch.clear();

  // The tetrahedra around v, breadth first across their faces through v (as finite_star_3), each
  // with its circumcentre relative to p.
  const double farthest_squared = kFarthestVertex * kFarthestVertex * offset_radius * offset_radius;
  double farthest_vertex_squared = 0.0;
  scratch.tetrahedra.push_back(v->cell());
  scratch.cell_index.insert(&*v->cell(), 0);
  for (std::size_t next = 0; next < scratch.tetrahedra.size(); ++next) {
    const CellHandle tetrahedron = scratch.tetrahedra[next];
    const int v_index = tetrahedron->index(v);
    auto& local = scratch.around.emplace_back();
    local.corner[static_cast<std::size_t>(v_index)] = kSelf;
    // The three other vertices by their info (the row, or a corner's negative index), so that the
    // circumcentre's rounding does not depend on how CGAL numbers the tetrahedron's vertices.
    Eigen::Index key[3];
    std::uint32_t corner_of[3];
    int count = 0;
    for (int j = 0; j < 4; ++j) {
      if (j == v_index) continue;
      const VertexHandle w = tetrahedron->vertex(j);
      // A frame corner (negative info) or the infinite vertex: the cell would depend on where the
      // frame is, which a tile of the cloud puts elsewhere; the clipped cube does not.
      if (triangulation.is_infinite(w) || w->info() < 0) return false;
      const auto discovered = static_cast<std::uint32_t>(scratch.neighbor_offsets.size());
      const auto [neighbor, is_new] = scratch.neighbor_index.insert(&*w, discovered);
      if (is_new) {
        scratch.face_order.emplace_back(w->info(), discovered);
        scratch.neighbor_offsets.push_back(relative(w));
        scratch.first_tetrahedron.push_back(static_cast<std::uint32_t>(next));
      }
      local.corner[static_cast<std::size_t>(j)] = neighbor;
      key[count] = w->info();
      corner_of[count++] = neighbor;
      const CellHandle across = tetrahedron->neighbor(j);
      const auto [across_index, unseen] = scratch.cell_index.insert(&*across, static_cast<std::uint32_t>(scratch.tetrahedra.size()));
      local.across[static_cast<std::size_t>(j)] = across_index;
      if (unseen) {
        __builtin_prefetch(&*across);
        scratch.tetrahedra.push_back(across);
      }
    }
    for (int a = 0; a < 2; ++a)
      for (int b = 2; b > a; --b)
        if (key[b] < key[b - 1]) {
          std::swap(key[b], key[b - 1]);
          std::swap(corner_of[b], corner_of[b - 1]);
        }
    scratch.tetrahedron_keys.push_back({key[0], key[1], key[2]});
    const Eigen::Vector3d corner[3] = {scratch.neighbor_offsets[corner_of[0]], scratch.neighbor_offsets[corner_of[1]],
                                       scratch.neighbor_offsets[corner_of[2]]};
    // The circumcentre x of p = 0, a, b, c solves 2 a·x = |a|², 2 b·x = |b|², 2 c·x = |c|².
    const Eigen::Vector3d bc = corner[1].cross(corner[2]), ca = corner[2].cross(corner[0]), ab = corner[0].cross(corner[1]);
    const double det = corner[0].dot(bc);
    const double norms = corner[0].norm() * corner[1].norm() * corner[2].norm();
    if (!(std::abs(det) >= kFlattestTetrahedron * norms)) return false;
    const Eigen::Vector3d centre =
        (corner[0].squaredNorm() * bc + corner[1].squaredNorm() * ca + corner[2].squaredNorm() * ab) / (2.0 * det);
    if (!(centre.squaredNorm() <= farthest_squared)) return false;
    farthest_vertex_squared = std::max(farthest_vertex_squared, centre.squaredNorm());
    scratch.vertices.push_back(centre);
  }

  // One face per neighbour w: the bisector of pw, its loop the tetrahedra around the edge pw. The
  // faces in the order of their neighbours' rows, each loop from its smallest tetrahedron key: the
  // moment sums them in that order, the same whatever order CGAL stored the star in (it depends on
  // the threads that built the triangulation).
  std::sort(scratch.face_order.begin(), scratch.face_order.end());
  for (const auto& [info, k] : scratch.face_order) {
    const Eigen::Vector3d& q = scratch.neighbor_offsets[k];
    const double length = q.norm();
    CellFace face{q / length, 0.5 * length, static_cast<std::uint32_t>(scratch.loops.size()), 0};
    const auto slot = [&](std::uint32_t tetrahedron, std::uint32_t corner) {
      const auto& corners = scratch.around[tetrahedron].corner;
      return static_cast<int>(std::find(corners.begin(), corners.end(), corner) - corners.begin());
    };
    const std::uint32_t first = scratch.first_tetrahedron[k];
    int x, y;
    others_in_even_order(slot(first, kSelf), slot(first, k), x, y);
    // In the tetrahedron (p, w, x, y) the next one around the edge is across the face opposite x,
    // and there the face to leave by is the one opposite y.
    std::uint32_t leave_opposite = scratch.around[first].corner[static_cast<std::size_t>(x)];
    std::uint32_t tetrahedron = first;
    do {
      scratch.loops.push_back(tetrahedron);
      const int opposite = slot(tetrahedron, leave_opposite);
      const int next_opposite = 6 - opposite - slot(tetrahedron, kSelf) - slot(tetrahedron, k);
      leave_opposite = scratch.around[tetrahedron].corner[static_cast<std::size_t>(next_opposite)];
      tetrahedron = scratch.around[tetrahedron].across[static_cast<std::size_t>(opposite)];
    } while (tetrahedron != first);
    const auto loop_begin = scratch.loops.begin() + face.first;
    const auto smallest = std::min_element(loop_begin, scratch.loops.end(), [&](std::uint32_t a, std::uint32_t b) {
      return scratch.tetrahedron_keys[a] < scratch.tetrahedron_keys[b];
    });
    std::rotate(loop_begin, smallest, scratch.loops.end());
    face.size = static_cast<std::uint32_t>(scratch.loops.size()) - face.first;
    scratch.faces.push_back(face);
  }
  // The cube's clips below compute each new vertex from the inside end of its edge, so the cell
  // they leave depends on the order of the vertices (that of CGAL's storage) only where a cube
  // plane passes through a vertex within the clip's tolerance (1e-12 R): there the new face's loop
  // is ordered from the vertices on the plane, and its sums round in another order.
  const bool beyond_cube = farthest_vertex_squared > 3.0 * offset_radius * offset_radius;
  cell.swap_in(scratch.vertices, scratch.faces, scratch.loops);
  // A cell reaching beyond the cube's corners is cut down to the cube, as the clipping
  // construction's cells are: what cell_second_moment is measured on.
  if (beyond_cube) {
    const double tolerance = 1e-12 * offset_radius;
    for (int axis = 0; axis < 3; ++axis)
      for (const double side : {-1.0, 1.0}) cell.clip(side * Eigen::Vector3d::Unit(axis), offset_radius, tolerance);
  }
  return true;
}

}  // namespace vcm::detail
