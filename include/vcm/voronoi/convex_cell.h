// include/vcm/voronoi/convex_cell.h — a convex polytope kept as vertices and planar faces, clipped
// by planes.
//
// In: a starting cube [−R, R]³ (coordinates centred at the site p, so p = 0), then half-spaces
// {x : n·x ≤ h}. Out: the distinct vertices, and the faces, each a plane (unit outward normal n,
// offset h = n·x on the face) and its loop of vertex indices, counter-clockwise seen from outside
// (right-handed about n). Faces share their vertices, so each vertex is computed and tested once
// per plane. This is the cell that voronoi_cell() certifies and cell_second_moment() integrates.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace vcm {

/// One planar face of a ConvexCell; its vertices are ConvexCell::loop(face).
struct CellFace {
  Eigen::Vector3d normal;   //!< unit, pointing out of the cell
  double offset = 0.0;      //!< h: normal·x = h on the face (h > 0: p is inside)
  std::uint32_t first = 0;  //!< where the loop starts in the cell's index list
  std::uint32_t size = 0;   //!< ≥ 3 vertices
};

/// A convex polytope containing the origin. Copyable value type; reset_to_cube() keeps the memory
/// for reuse in a hot loop.
class ConvexCell {
 public:
  /// Resets to the cube [−half_side, half_side]³.
  void reset_to_cube(double half_side);

  /// Replaces the cell by the polytope given as its vertices and faces (each face's loop indexes
  /// `vertices`, counter-clockwise about its outward unit normal), swapped in: the arguments get
  /// the cell's previous storage, for reuse. Not checked: the caller builds a convex polytope
  /// (a Voronoi cell read from a Delaunay star, src/voronoi/star_cell.h).
  void swap_in(std::vector<Eigen::Vector3d>& vertices, std::vector<CellFace>& faces, std::vector<std::uint32_t>& loops) {
    vertices_.swap(vertices);
    faces_.swap(faces);
    loops_.swap(loops);
  }

  /// Keeps {x : normal·x ≤ offset}. normal need not be unit. Vertices within `tolerance` of the
  /// plane (in units of x) count as on it, so a plane through a vertex or an edge — co-spherical
  /// samples, square grids — changes nothing and adds no sliver face. A plane within 1000
  /// tolerances of an existing face's plane over the whole cell (near-duplicate samples) is
  /// skipped: it could only shave off a sliver that thin.
  /// @return true if the cell changed
  bool clip(const Eigen::Vector3d& normal, double offset, double tolerance);

  [[nodiscard]] const std::vector<CellFace>& faces() const { return faces_; }

  /// Every vertex of the cell, once; each belongs to at least one face.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }

  /// A face's vertex indices (into vertices()), counter-clockwise about its normal.
  [[nodiscard]] std::span<const std::uint32_t> loop(const CellFace& face) const {
    return {loops_.data() + face.first, face.size};
  }

  /// The distinct vertices, merged within `tolerance` (max norm), appended to `vertices` after
  /// clearing it.
  void collect_vertices(std::vector<Eigen::Vector3d>& vertices, double tolerance) const;

  /// Largest |v| over the vertices: the radius of the smallest origin-centred ball holding the cell.
  [[nodiscard]] double max_vertex_norm() const;

 private:
  [[nodiscard]] bool coincides_with_a_face(const Eigen::Vector3d& unit_normal, double tolerance) const;
  std::uint32_t crossing(std::uint32_t a, std::uint32_t b);  // new vertex on edge ab, shared by its two faces
  void add_cut_face(const Eigen::Vector3d& unit_normal, double unit_offset);  // by angle
  bool chain_cut_face(std::uint32_t first_new, const Eigen::Vector3d& unit_normal, double unit_offset);
  void drop_unreferenced_vertices();

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<CellFace> faces_;
  std::vector<std::uint32_t> loops_;  // the faces' loops, one after the other
  // Scratch of clip(), kept to avoid allocations: the cell being built, then swapped in.
  std::vector<double> distances_;          // signed distance of each vertex to the plane
  std::vector<std::uint32_t> renumbered_;  // old vertex index → new one (kNone: cut off)
  std::vector<Eigen::Vector3d> next_vertices_;
  std::vector<CellFace> next_faces_;
  std::vector<std::uint32_t> next_loops_;
  struct Crossing {
    std::uint32_t inside;  // the edge's end inside the plane (old index)
    std::uint32_t vertex;  // the new vertex on the edge (new index)
    std::uint32_t next;    // the next crossing of the same outside end, or none
  };
  std::vector<Crossing> crossings_;
  std::vector<std::uint32_t> first_crossing_;  // old index of an outside end → its first crossing
  std::vector<std::uint32_t> cut_;        // new indices of the vertices on the plane
  std::vector<std::pair<double, std::uint32_t>> by_angle_;  // cut_ by angle about the new face's centroid
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cut_edges_;  // new face's edges (from, to)
  std::vector<std::uint32_t> successor_;  // crossing − first_new → the next corner of the new face
};

}  // namespace vcm
