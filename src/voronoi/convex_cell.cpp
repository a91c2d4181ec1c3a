// src/voronoi/convex_cell.cpp — clipping of a convex polytope stored as shared vertices and faces.
//
// Why faces and not a vertex graph: cells of regular samplings (grids, co-spherical points) have
// vertices where more than three planes meet. Clipping each face's loop on its own
// (Sutherland–Hodgman) with one tolerance for "on the plane" handles those without topology
// repair; the new face is the convex polygon of the points on the plane: chained from the edges
// the cut faces leave on it when no vertex lies on the plane, ordered by angle otherwise. The
// faces index one vertex list, so a plane costs one signed distance per vertex (a cell of a
// surface sample has about 20 vertices and 54 face corners) and a cut edge yields one new vertex,
// shared by its two faces. Cells have a few dozen vertices, so linear scans beat any adjacency
// structure.
#include "vcm/voronoi/convex_cell.h"

#include "common/pseudo_angle.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vcm {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// A plane that nearly coincides with a face — the bisectors of two samples 1e-12 apart, seen
// from a third — lies within the tolerance band of that face's vertices, so each face would take
// its own in/out decisions and the polytope would tear (measured on a cloud with a copy of every
// sample 1e-12 away: V off by up to 40%). Where it stays within kCoincidentBand tolerances of the
// face's plane over the whole cell (checked at every vertex: the gap between two planes is
// affine), it can only shave a sliver that thin (1e-9 R) off the cell, and it is skipped. 1000
// measured best: copies 1e-13 to 1e-8 apart then match the slicing reference to 4e-9 (100 left
// 2e-6 at 1e-11; 10000 costs accuracy at 1e-9).
constexpr double kCoincidentBand = 1000.0;

}  // namespace

void ConvexCell::reset_to_cube(double half_side) {
  const double s = half_side;
  using V = Eigen::Vector3d;
  vertices_.assign({V(-s, -s, -s), V(s, -s, -s), V(s, s, -s), V(-s, s, -s),  //
                    V(-s, -s, s), V(s, -s, s), V(s, s, s), V(-s, s, s)});
  // Each loop counter-clockwise seen from outside.
  loops_.assign({1, 2, 6, 5,    // +x
                 0, 4, 7, 3,    // −x
                 3, 7, 6, 2,    // +y
                 0, 1, 5, 4,    // −y
                 4, 5, 6, 7,    // +z
                 0, 3, 2, 1});  // −z
  const V normals[6] = {V(1, 0, 0), V(-1, 0, 0), V(0, 1, 0), V(0, -1, 0), V(0, 0, 1), V(0, 0, -1)};
  faces_.clear();
  for (std::uint32_t f = 0; f < 6; ++f) faces_.push_back(CellFace{normals[f], s, 4 * f, 4});
}

bool ConvexCell::coincides_with_a_face(const Eigen::Vector3d& unit_normal, double tolerance) const {
  for (const CellFace& face : faces_) {
    if (unit_normal.dot(face.normal) < 1.0 - 1e-10) continue;  // not parallel to a few 1e-5
    bool coincident = true;
    for (std::size_t v = 0; v < vertices_.size() && coincident; ++v) {
      const double gap = distances_[v] - (face.normal.dot(vertices_[v]) - face.offset);
      coincident = std::abs(gap) <= kCoincidentBand * tolerance;
    }
    if (coincident) return true;
  }
  return false;
}

std::uint32_t ConvexCell::crossing(std::uint32_t a, std::uint32_t b) {
  // Exactly one end is strictly beyond the plane; its few crossings (one per edge, about three)
  // are chained from it, so a lookup reads those, not every crossing of the cut.
  const std::uint32_t outside = distances_[a] > 0.0 ? a : b, inside = a ^ b ^ outside;
  for (std::uint32_t k = first_crossing_[outside]; k != kNone; k = crossings_[k].next)
    if (crossings_[k].inside == inside) return crossings_[k].vertex;
  // Computed from the inside end, so both faces of the edge get the same point, and its rounding
  // is that of its distance to the inside end: the outside end can lie far away (a Voronoi vertex
  // 1000 R out, cut by the cube) without costing digits. One end is strictly inside and the other
  // strictly outside the tolerance band: the fraction is in (0, 1).
  const double d_inside = distances_[inside], d_outside = distances_[outside];
  const auto index = static_cast<std::uint32_t>(next_vertices_.size());
  next_vertices_.push_back(vertices_[inside] + (d_inside / (d_inside - d_outside)) * (vertices_[outside] - vertices_[inside]));
  crossings_.push_back({inside, index, first_crossing_[outside]});
  first_crossing_[outside] = static_cast<std::uint32_t>(crossings_.size() - 1);
  cut_.push_back(index);
  return index;
}

// The new face: the points on the plane, in convex position, ordered counter-clockwise about
// unit_normal by their angle around the centroid.
void ConvexCell::add_cut_face(const Eigen::Vector3d& unit_normal, double unit_offset) {
  if (cut_.size() < 3) return;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const std::uint32_t index : cut_) centroid += next_vertices_[index];
  centroid /= static_cast<double>(cut_.size());
  const Eigen::Vector3d axis_u = (next_vertices_[cut_.front()] - centroid).normalized();
  const Eigen::Vector3d axis_v = unit_normal.cross(axis_u);
  // A face has a handful of points: insertion sort on (angle, index) pairs.
  by_angle_.clear();
  for (const std::uint32_t index : cut_) {
    const Eigen::Vector3d offset = next_vertices_[index] - centroid;
    by_angle_.emplace_back(detail::pseudo_angle(offset.dot(axis_v), offset.dot(axis_u)), index);
    for (std::size_t j = by_angle_.size() - 1; j > 0 && by_angle_[j - 1].first > by_angle_[j].first; --j)
      std::swap(by_angle_[j - 1], by_angle_[j]);
  }
  const auto first = static_cast<std::uint32_t>(next_loops_.size());
  for (const auto& [angle, index] : by_angle_) next_loops_.push_back(index);
  next_faces_.push_back(CellFace{unit_normal, unit_offset, first, static_cast<std::uint32_t>(cut_.size())});
}

// The new face from the edges the crossed faces left on the plane (general position: cut_ holds
// only the crossings, indices first_new, first_new + 1, …), chained from the first crossing.
// False, and nothing added, if they do not close into one loop through every crossing.
bool ConvexCell::chain_cut_face(std::uint32_t first_new, const Eigen::Vector3d& unit_normal, double unit_offset) {
  if (cut_.size() < 3 || cut_edges_.size() != cut_.size()) return false;
  successor_.assign(cut_.size(), kNone);
  for (const auto& [from, to] : cut_edges_) successor_[from - first_new] = to;
  const auto first = static_cast<std::uint32_t>(next_loops_.size());
  std::uint32_t vertex = cut_.front();
  for (std::size_t step = 0; step < cut_.size(); ++step) {
    next_loops_.push_back(vertex);
    vertex = successor_[vertex - first_new];
    if (vertex == kNone || (vertex == cut_.front()) != (step + 1 == cut_.size())) {
      next_loops_.resize(first);
      return false;
    }
  }
  next_faces_.push_back(CellFace{unit_normal, unit_offset, first, static_cast<std::uint32_t>(cut_.size())});
  return true;
}

// A vertex on the plane whose faces were all dropped, with too few points for a new face, belongs
// to no face any more (degenerate cuts only): it is removed so that vertices() holds only corners.
void ConvexCell::drop_unreferenced_vertices() {
  renumbered_.assign(next_vertices_.size(), kNone);
  for (const std::uint32_t index : next_loops_) renumbered_[index] = 0;
  std::uint32_t kept = 0;
  for (std::size_t v = 0; v < next_vertices_.size(); ++v) {
    if (renumbered_[v] == kNone) continue;
    next_vertices_[kept] = next_vertices_[v];
    renumbered_[v] = kept++;
  }
  if (kept == next_vertices_.size()) return;
  next_vertices_.resize(kept);
  for (std::uint32_t& index : next_loops_) index = renumbered_[index];
}

bool ConvexCell::clip(const Eigen::Vector3d& normal, double offset, double tolerance) {
  const double length = normal.norm();
  const Eigen::Vector3d unit_normal = normal / length;
  const double unit_offset = offset / length;

  const std::size_t vertex_count = vertices_.size();
  distances_.resize(vertex_count);
  bool any_outside = false;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    distances_[v] = unit_normal.dot(vertices_[v]) - unit_offset;
    any_outside = any_outside || distances_[v] > tolerance;
  }
  if (!any_outside || coincides_with_a_face(unit_normal, tolerance)) return false;

  // Vertices inside or on the plane keep their order; those beyond it go.
  next_vertices_.clear();
  renumbered_.resize(vertex_count);
  cut_.clear();
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (distances_[v] > tolerance) {
      renumbered_[v] = kNone;
      continue;
    }
    renumbered_[v] = static_cast<std::uint32_t>(next_vertices_.size());
    if (distances_[v] >= -tolerance) cut_.push_back(renumbered_[v]);
    next_vertices_.push_back(vertices_[v]);
  }

  // In general position (no vertex on the plane) each face the plane crosses leaves it at one
  // crossing and comes back at another; the new face runs that edge the other way.
  const bool vertices_on_plane = !cut_.empty();
  const auto first_new = static_cast<std::uint32_t>(next_vertices_.size());
  cut_edges_.clear();
  next_faces_.clear();
  next_loops_.clear();
  crossings_.clear();
  first_crossing_.assign(vertex_count, kNone);
  for (const CellFace& face : faces_) {
    const std::uint32_t* loop = loops_.data() + face.first;
    bool any_strictly_inside = false;
    for (std::uint32_t i = 0; i < face.size; ++i) any_strictly_inside |= distances_[loop[i]] < -tolerance;
    // A face with no vertex strictly inside keeps at most a sliver within the tolerance of the
    // plane, which the new face covers.
    if (!any_strictly_inside) continue;
    CellFace kept{face.normal, face.offset, static_cast<std::uint32_t>(next_loops_.size()), 0};
    std::uint32_t leaves = kNone, returns = kNone;
    for (std::uint32_t i = 0; i < face.size; ++i) {
      const std::uint32_t a = loop[i], b = loop[i + 1 == face.size ? 0 : i + 1];
      const double da = distances_[a], db = distances_[b];
      if (da <= tolerance) next_loops_.push_back(renumbered_[a]);
      // A crossing only between a vertex strictly inside and one strictly beyond: an end within
      // the tolerance is the crossing itself.
      if (da < -tolerance && db > tolerance) next_loops_.push_back(leaves = crossing(a, b));
      if (da > tolerance && db < -tolerance) next_loops_.push_back(returns = crossing(a, b));
    }
    if (leaves != kNone && returns != kNone) cut_edges_.push_back({returns, leaves});
    kept.size = static_cast<std::uint32_t>(next_loops_.size()) - kept.first;
    if (kept.size >= 3)
      next_faces_.push_back(kept);
    else
      next_loops_.resize(kept.first);
  }
  if (vertices_on_plane || !chain_cut_face(first_new, unit_normal, unit_offset)) add_cut_face(unit_normal, unit_offset);
  // Vertices strictly inside keep a face (one with such a vertex keeps ≥ 3 corners), crossings
  // belong to such faces, and the points on the plane to the new face when it has ≥ 3 of them.
  if (cut_.size() < 3) drop_unreferenced_vertices();
  vertices_.swap(next_vertices_);
  faces_.swap(next_faces_);
  loops_.swap(next_loops_);
  return true;
}

void ConvexCell::collect_vertices(std::vector<Eigen::Vector3d>& vertices, double tolerance) const {
  vertices.clear();
  for (const Eigen::Vector3d& vertex : vertices_) {
    const bool duplicate = std::any_of(vertices.begin(), vertices.end(), [&](const Eigen::Vector3d& existing) {
      return (existing - vertex).cwiseAbs().maxCoeff() <= tolerance;
    });
    if (!duplicate) vertices.push_back(vertex);
  }
}

double ConvexCell::max_vertex_norm() const {
  double largest = 0.0;
  for (const Eigen::Vector3d& vertex : vertices_) largest = std::max(largest, vertex.norm());
  return largest;
}

}  // namespace vcm
