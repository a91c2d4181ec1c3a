// src/planar/planar_vcm.cpp — see include/vcm/planar/planar_vcm.h.
//
// Per point p (in parallel): (1) the square [−R,R]² centred at p; (2) clip it by the bisector of
// every Delaunay neighbour within 2R (Sutherland–Hodgman); (3) the exact moment of polygon ∩ disc
// (triangles inside, sectors outside); (4) copies receive V/k.
#include "vcm/planar/planar_vcm.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "delaunay_neighbors_2d.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Keeps {x : normal·x ≤ offset} of a convex polygon (Sutherland–Hodgman). Vertices within
// `tolerance` of the line count as on it, so near-parallel bisectors do not create slivers.
void clip(const Eigen::Vector2d& normal, double offset, double tolerance, Polygon& polygon, Polygon& scratch) {
  scratch.clear();
  const std::size_t count = polygon.size();
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % count];
    const double side_a = normal.dot(a) - offset, side_b = normal.dot(b) - offset;
    const bool keep_a = side_a <= tolerance, keep_b = side_b <= tolerance;
    if (keep_a) scratch.push_back(a);
    if (keep_a != keep_b && std::abs(side_a) > tolerance && std::abs(side_b) > tolerance)
      scratch.push_back(a + (side_a / (side_a - side_b)) * (b - a));
  }
  polygon.swap(scratch);
}

// (R⁴/4) ∫ ωωᵀ dθ over the sector from direction a to direction b (counter-clockwise, < π).
Eigen::Matrix2d sector_moment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) {
  const double angle = std::atan2(cross(a, b), a.dot(b));
  const Eigen::Vector2d u = a.normalized(), v = b.normalized();
  const double sin2_difference = 2.0 * (v.x() * v.y() - u.x() * u.y());                         // sin 2θ_B − sin 2θ_A
  const double cos2_difference = (v.x() * v.x() - v.y() * v.y()) - (u.x() * u.x() - u.y() * u.y());  // cos 2θ_B − cos 2θ_A
  const double scale = 0.25 * radius * radius * radius * radius;
  Eigen::Matrix2d moment;
  moment(0, 0) = scale * (0.5 * angle + 0.25 * sin2_difference);
  moment(1, 1) = scale * (0.5 * angle - 0.25 * sin2_difference);
  moment(0, 1) = moment(1, 0) = -scale * 0.25 * cos2_difference;
  return moment;
}

// ∫ x xᵀ over the triangle (0, a, b): (det[a b]/24)(2aaᵀ + 2bbᵀ + abᵀ + baᵀ).
Eigen::Matrix2d triangle_moment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Matrix2d mixed = a * b.transpose();
  return (cross(a, b) / 24.0) * (2.0 * a * a.transpose() + 2.0 * b * b.transpose() + mixed + mixed.transpose());
}

// One edge a→b of the fan: the part inside the disc is a triangle, the parts outside sectors.
Eigen::Matrix2d edge_moment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) {
  // |a + t(b − a)|² = R²: t² |d|² + 2t a·d + |a|² − R² = 0.
  const Eigen::Vector2d d = b - a;
  const double qa = d.squaredNorm(), qb = a.dot(d), qc = a.squaredNorm() - radius * radius;
  const double discriminant = qb * qb - qa * qc;
  if (!(qa > 0.0) || discriminant <= 0.0) return sector_moment(a, b, radius);
  const double root = std::sqrt(discriminant);
  // Stable roots: t1 t2 = qc/qa.
  const double far = qb >= 0.0 ? (-qb - root) / qa : (-qb + root) / qa;
  const double near = far != 0.0 ? qc / (qa * far) : 0.0;
  const double enter = std::max(0.0, std::min(far, near)), leave = std::min(1.0, std::max(far, near));
  if (!(enter < leave)) return sector_moment(a, b, radius);
  const Eigen::Vector2d inside_begin = enter > 0.0 ? Eigen::Vector2d(a + enter * d) : a;
  const Eigen::Vector2d inside_end = leave < 1.0 ? Eigen::Vector2d(a + leave * d) : b;
  Eigen::Matrix2d moment = triangle_moment(inside_begin, inside_end);
  if (enter > 0.0) moment += sector_moment(a, inside_begin, radius);
  if (leave < 1.0) moment += sector_moment(inside_end, b, radius);
  return moment;
}

}  // namespace

Eigen::Matrix2d polygon_disc_second_moment(const Points2& polygon, double radius) {
  if (polygon.rows() < 3) throw std::invalid_argument("polygon: at least 3 vertices are needed");
  detail::validate_positive(radius, "radius");
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
  for (Eigen::Index k = 0; k < polygon.rows(); ++k)
    moment += edge_moment(polygon.row(k).transpose(), polygon.row((k + 1) % polygon.rows()).transpose(), radius);
  return moment;
}

CovarianceList2 planar_vcm(const Points2& points, double offset_radius, const PlanarVcmOptions& options) {
  if (points.rows() < 1) throw std::invalid_argument("points: 0 given, at least 1 is needed");
  if (!points.allFinite()) throw std::invalid_argument("points: a coordinate is not finite");
  detail::validate_positive(offset_radius, "offset_radius");
  if (offset_radius < 1e-75 || offset_radius > 1e75)
    throw std::invalid_argument("offset_radius must lie in [1e-75, 1e75], got " + std::to_string(offset_radius));
  detail::check_threads(options.threads);
  const detail::DelaunayNeighbors2 neighbors = detail::delaunay_neighbors_2d(points);
  const double radius = offset_radius;
  const double tolerance = 1e-12 * radius;
  CovarianceList2 result(static_cast<std::size_t>(points.rows()));
  detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t i) {
    if (neighbors.site_of[i] != static_cast<Eigen::Index>(i)) return;  // copies: filled below
    const Eigen::Vector2d p = points.row(static_cast<Eigen::Index>(i)).transpose();
    // (1) [−R,R]² ⊇ B(0,R), counter-clockwise.
    thread_local Polygon polygon, scratch;
    polygon = {{-radius, -radius}, {radius, -radius}, {radius, radius}, {-radius, radius}};
    // (2) Bisector of q: {x : (q−p)·x ≤ |q−p|²/2}; it misses B(0,R) when |q−p| > 2R.
    for (std::size_t k = neighbors.offsets[i]; k < neighbors.offsets[i + 1]; ++k) {
      const Eigen::Vector2d q = points.row(neighbors.indices[k]).transpose() - p;
      const double length = q.norm();
      if (length > 2.0 * radius) continue;
      clip(q / length, 0.5 * length, tolerance, polygon, scratch);
    }
    // (3)
    Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
    for (std::size_t k = 0; k < polygon.size(); ++k)
      moment += edge_moment(polygon[k], polygon[(k + 1) % polygon.size()], radius);
    // (4)
    result[i] = moment / neighbors.copy_count[i];
  });
  for (std::size_t i = 0; i < result.size(); ++i) {
    const auto site = static_cast<std::size_t>(neighbors.site_of[i]);
    if (site != i) result[i] = result[site];
  }
  return result;
}

}  // namespace vcm
