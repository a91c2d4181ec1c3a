// src/voronoi/convex_cell.cpp — face-by-face clipping of a convex polytope.
//
// Why faces and not a vertex graph: cells of regular samplings (grids, co-spherical points) have
// vertices where more than three planes meet. Clipping each face polygon on its own
// (Sutherland–Hodgman) with one tolerance for "on the plane" handles those without topology
// repair; the new face is the convex polygon of the cut points, ordered by angle. Cells have a
// few dozen vertices, so the linear scans are cheaper than maintaining adjacency.
#include "vcm/voronoi/convex_cell.h"

#include "common/pseudo_angle.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace vcm {
namespace {

void append_unless_duplicate(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& point,
                             double tolerance) {
  for (const Eigen::Vector3d& existing : points) {
    if ((existing - point).cwiseAbs().maxCoeff() <= tolerance) return;
  }
  points.push_back(point);
}

// Orders the cut points counter-clockwise about `normal` (they are in convex position).
void sort_counter_clockwise(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& point : points) centroid += point;
  centroid /= static_cast<double>(points.size());
  const Eigen::Vector3d axis_u = (points.front() - centroid).normalized();
  const Eigen::Vector3d axis_v = normal.cross(axis_u);
  thread_local std::vector<std::pair<double, Eigen::Vector3d>> by_angle;
  by_angle.clear();
  for (const Eigen::Vector3d& point : points) {
    const Eigen::Vector3d offset = point - centroid;
    by_angle.emplace_back(detail::pseudo_angle(offset.dot(axis_v), offset.dot(axis_u)), point);
  }
  std::sort(by_angle.begin(), by_angle.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = by_angle[i].second;
}

}  // namespace

std::vector<Eigen::Vector3d> ConvexCell::take_spare_polygon() {
  if (spare_polygons_.empty()) return {};
  std::vector<Eigen::Vector3d> polygon = std::move(spare_polygons_.back());
  spare_polygons_.pop_back();
  polygon.clear();
  return polygon;
}

void ConvexCell::recycle_faces_from(std::size_t first) {
  for (std::size_t f = first; f < faces_.size(); ++f) spare_polygons_.push_back(std::move(faces_[f].polygon));
  faces_.resize(first);
}

void ConvexCell::reset_to_cube(double half_side) {
  recycle_faces_from(0);
  const double s = half_side;
  // Each face listed counter-clockwise seen from outside.
  const auto add = [&](const Eigen::Vector3d& normal, std::initializer_list<Eigen::Vector3d> loop) {
    std::vector<Eigen::Vector3d> polygon = take_spare_polygon();
    polygon.assign(loop);
    faces_.push_back(CellFace{normal, s, std::move(polygon)});
  };
  using V = Eigen::Vector3d;
  add(V(1, 0, 0), {V(s, -s, -s), V(s, s, -s), V(s, s, s), V(s, -s, s)});
  add(V(-1, 0, 0), {V(-s, -s, -s), V(-s, -s, s), V(-s, s, s), V(-s, s, -s)});
  add(V(0, 1, 0), {V(-s, s, -s), V(-s, s, s), V(s, s, s), V(s, s, -s)});
  add(V(0, -1, 0), {V(-s, -s, -s), V(s, -s, -s), V(s, -s, s), V(-s, -s, s)});
  add(V(0, 0, 1), {V(-s, -s, s), V(s, -s, s), V(s, s, s), V(-s, s, s)});
  add(V(0, 0, -1), {V(-s, -s, -s), V(-s, s, -s), V(s, s, -s), V(s, -s, -s)});
}

bool ConvexCell::clip(const Eigen::Vector3d& normal, double offset, double tolerance) {
  const double length = normal.norm();
  const Eigen::Vector3d unit_normal = normal / length;
  const double unit_offset = offset / length;
  const auto signed_distance = [&](const Eigen::Vector3d& x) {
    return unit_normal.dot(x) - unit_offset;
  };

  // A plane that nearly coincides with a face — the bisectors of two samples 1e-12 apart, seen
  // from a third — lies within the tolerance band of that face's vertices, so each face would
  // take its own in/out decisions and the polytope would tear (measured on a cloud with a copy
  // of every sample 1e-12 away: V off by up to 40%). Where it stays within kCoincidentBand
  // tolerances of the face's plane over the whole cell (checked at every vertex: the gap between
  // two planes is affine), it can only shave a sliver that thin (1e-9 R) off the cell, and it is
  // skipped. 1000 measured best: copies 1e-13 to 1e-8 apart then match the slicing reference to
  // 4e-9 (100 left 2e-6 at 1e-11; 10000 costs accuracy at 1e-9).
  constexpr double kCoincidentBand = 1000.0;
  for (const CellFace& face : faces_) {
    if (unit_normal.dot(face.normal) < 1.0 - 1e-10) continue;  // not parallel to a few 1e-5
    bool coincident = true;
    for (const CellFace& other : faces_) {
      for (const Eigen::Vector3d& vertex : other.polygon) {
        const double gap = signed_distance(vertex) - (face.normal.dot(vertex) - face.offset);
        if (std::abs(gap) > kCoincidentBand * tolerance) {
          coincident = false;
          break;
        }
      }
      if (!coincident) break;
    }
    if (coincident) return false;
  }

  // Each vertex's signed distance, once: face f's start at distance_begin_[f].
  distances_.clear();
  distance_begin_.clear();
  bool any_outside = false;
  for (const CellFace& face : faces_) {
    distance_begin_.push_back(distances_.size());
    for (const Eigen::Vector3d& vertex : face.polygon) {
      const double distance = signed_distance(vertex);
      any_outside = any_outside || distance > tolerance;
      distances_.push_back(distance);
    }
  }
  if (!any_outside) return false;

  cut_points_.clear();
  std::size_t kept = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    std::vector<Eigen::Vector3d>& polygon = faces_[f].polygon;
    const double* distance = distances_.data() + distance_begin_[f];
    const std::size_t count = polygon.size();
    // Faces the plane leaves alone — every vertex inside, none within the tolerance of the plane
    // — are kept as they are (clipping them would copy the same polygon).
    bool untouched = true;
    for (std::size_t i = 0; i < count && untouched; ++i) untouched = distance[i] < -tolerance;
    if (untouched) {
      if (kept != f) std::swap(faces_[kept], faces_[f]);
      ++kept;
      continue;
    }
    clipped_.clear();
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t next = i + 1 == count ? 0 : i + 1;
      const Eigen::Vector3d& a = polygon[i];
      const Eigen::Vector3d& b = polygon[next];
      const double da = distance[i];
      const double db = distance[next];
      const bool a_inside = da <= tolerance;
      const bool b_inside = db <= tolerance;
      if (a_inside) {
        clipped_.push_back(a);
        if (da >= -tolerance) append_unless_duplicate(cut_points_, a, tolerance);
      }
      if (a_inside != b_inside) {
        // One end is beyond the tolerance band and the other is not, so da ≠ db.
        const Eigen::Vector3d crossing = a + (da / (da - db)) * (b - a);
        clipped_.push_back(crossing);  // near-duplicates of a or b are removed below
        append_unless_duplicate(cut_points_, crossing, tolerance);
      }
    }
    // Drop consecutive duplicates created by near-vertex crossings (in place, no allocation).
    std::size_t unique = 0;
    for (std::size_t i = 0; i < clipped_.size(); ++i) {
      if (unique == 0 || (clipped_[unique - 1] - clipped_[i]).cwiseAbs().maxCoeff() > tolerance)
        clipped_[unique++] = clipped_[i];
    }
    while (unique > 1 && (clipped_[unique - 1] - clipped_[0]).cwiseAbs().maxCoeff() <= tolerance) --unique;
    clipped_.resize(unique);
    if (unique >= 3) {
      if (kept != f) std::swap(faces_[kept], faces_[f]);
      faces_[kept].polygon.swap(clipped_);  // the old polygon's storage becomes the next scratch
      ++kept;
    }
  }
  recycle_faces_from(kept);

  if (cut_points_.size() >= 3) {
    sort_counter_clockwise(cut_points_, unit_normal);
    std::vector<Eigen::Vector3d> polygon = take_spare_polygon();
    polygon.assign(cut_points_.begin(), cut_points_.end());
    faces_.push_back(CellFace{unit_normal, unit_offset, std::move(polygon)});
  }
  return true;
}

void ConvexCell::collect_vertices(std::vector<Eigen::Vector3d>& vertices, double tolerance) const {
  vertices.clear();
  for (const CellFace& face : faces_) {
    for (const Eigen::Vector3d& vertex : face.polygon) append_unless_duplicate(vertices, vertex, tolerance);
  }
}

double ConvexCell::max_vertex_norm() const {
  double largest = 0.0;
  for (const CellFace& face : faces_) {
    for (const Eigen::Vector3d& vertex : face.polygon) largest = std::max(largest, vertex.norm());
  }
  return largest;
}

}  // namespace vcm
