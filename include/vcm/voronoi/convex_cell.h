// include/vcm/voronoi/convex_cell.h — a convex polytope kept as planar faces, clipped by planes.
//
// In: a starting cube [−R, R]³ (coordinates centred at the site p, so p = 0), then half-spaces
// {x : n·x ≤ h}. Out: the faces, each a plane (unit outward normal n, offset h = n·x on the face)
// and its polygon, counter-clockwise seen from outside (right-handed about n).
// This is the cell that voronoi_cell() certifies and cell_second_moment() integrates.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace vcm {

/// One planar face of a ConvexCell.
struct CellFace {
  Eigen::Vector3d normal;                //!< unit, pointing out of the cell
  double offset = 0.0;                   //!< h: normal·x = h on the face (h > 0: p is inside)
  std::vector<Eigen::Vector3d> polygon;  //!< ≥ 3 vertices, counter-clockwise about normal
};

/// A convex polytope containing the origin, stored face by face. Copyable value type; clear()
/// keeps the memory for reuse in a hot loop.
class ConvexCell {
 public:
  /// Resets to the cube [−half_side, half_side]³.
  void reset_to_cube(double half_side);

  /// Keeps {x : normal·x ≤ offset}. normal need not be unit. Vertices within `tolerance` of the
  /// plane (in units of x) count as on it, so a plane through a vertex or an edge — co-spherical
  /// samples, square grids — changes nothing and adds no sliver face. A plane within 1000
  /// tolerances of an existing face's plane over the whole cell (near-duplicate samples) is
  /// skipped: it could only shave off a sliver that thin.
  /// @return true if the cell changed
  bool clip(const Eigen::Vector3d& normal, double offset, double tolerance);

  [[nodiscard]] const std::vector<CellFace>& faces() const { return faces_; }

  /// The distinct vertices (faces share them), appended to `vertices` after clearing it.
  void collect_vertices(std::vector<Eigen::Vector3d>& vertices, double tolerance) const;

  /// Largest |v| over the vertices: the radius of the smallest origin-centred ball holding the cell.
  [[nodiscard]] double max_vertex_norm() const;

 private:
  std::vector<Eigen::Vector3d> take_spare_polygon();
  void recycle_faces_from(std::size_t first);  // drops faces [first, end), keeping their storage

  std::vector<CellFace> faces_;
  std::vector<std::vector<Eigen::Vector3d>> spare_polygons_;  // storage reused by later faces
  std::vector<Eigen::Vector3d> cut_points_;   // scratch: points on the clipping plane
  std::vector<Eigen::Vector3d> clipped_;      // scratch: one clipped polygon
  std::vector<double> distances_;             // scratch: signed distance of every polygon vertex
  std::vector<std::size_t> distance_begin_;   // scratch: face f's first entry in distances_
};

}  // namespace vcm
