// src/sample/parametric_surfaces.cpp — the shapes with a unit parameter square (u, v) ∈ [0, 1]²:
// the folded rectangle (§7.3.2), the two graphs of §6.1 and the cylinder between two planes
// (§6.2.2). Each gives the exact point, normal, principal curvatures and directions at (u, v).
#include "sample/sample_support.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vcm::detail {
namespace {

// §6.2.2 cylinder-planes: radius ρ (the paper's 0.1: curvature 10 on the cylinder), plane length
// L in x, half height h in z (our choice; the paper does not give them).
constexpr double kCylinderRadius = 0.1;
constexpr double kPlaneLength = 0.5;
constexpr double kHalfHeight = 0.5;

/// Distance from (u, v) to the border of the square [lo, hi]², in its own units.
double square_border_distance(double x, double y, double lo, double hi) {
  return std::min({x - lo, hi - x, y - lo, hi - y});
}

/// The graph z = f(x, y) from f and its derivatives (§6.1): X = (x, y, f),
/// n = (−f_x, −f_y, 1) / √(1 + f_x² + f_y²), curvatures from the fundamental forms.
SurfacePoint graph_point(double x, double y, double f, double f_x, double f_y, double f_xx,
                         double f_xy, double f_yy) {
  SurfacePoint point;
  point.position = {x, y, f};
  point.normal = Eigen::Vector3d(-f_x, -f_y, 1.0).normalized();
  set_principal_frame({1.0, 0.0, f_x}, {0.0, 1.0, f_y}, {0.0, 0.0, f_xx}, {0.0, 0.0, f_xy},
                      {0.0, 0.0, f_yy}, point);
  return point;
}

/// §7.3.2: s = 2u − 1 across the fold, y = 2v − 1 along it, β = half the angle between normals.
SurfacePoint folded_rectangle_point(double u, double v, double angle_degrees) {
  const double beta = 0.5 * angle_degrees * kPi / 180.0;
  const double s = 2.0 * u - 1.0;
  const double y = 2.0 * v - 1.0;
  const double side = s >= 0.0 ? 1.0 : -1.0;  // face F+ (x >= 0) or its mirror image F−
  SurfacePoint point;
  point.position = std::abs(s) * Eigen::Vector3d(side * std::cos(beta), 0.0, -std::sin(beta)) +
                   Eigen::Vector3d(0.0, y, 0.0);
  point.normal = {side * std::sin(beta), 0.0, std::cos(beta)};
  point.boundary_distance = std::min(1.0 - std::abs(s), 1.0 - std::abs(y));  // unrolled: a square
  return point;  // flat faces: κ1 = κ2 = 0, directions NaN
}

/// §6.2.2: arc length σ along the profile (upper plane, half circle, lower plane), z = (2v − 1) h.
SurfacePoint cylinder_planes_point(double u, double v) {
  const double rho = kCylinderRadius;
  const double arc_end = kPlaneLength + kPi * rho;
  const double total = arc_end + kPlaneLength;
  const double sigma = u * total;
  const double z = (2.0 * v - 1.0) * kHalfHeight;
  SurfacePoint point;
  if (sigma < kPlaneLength) {  // upper plane y = ρ, from x = L towards 0
    point.position = {kPlaneLength - sigma, rho, z};
    point.normal = {0.0, 1.0, 0.0};
  } else if (sigma <= arc_end) {  // half circle, φ from 0 at (0, ρ) through (−ρ, 0) to π
    const double phi = (sigma - kPlaneLength) / rho;
    point.position = {-rho * std::sin(phi), rho * std::cos(phi), z};
    point.normal = {-std::sin(phi), std::cos(phi), 0.0};
    // dn/dσ = (1/ρ) × the unit tangent of the circle: κ1 = 1/ρ along it, κ2 = 0 along z
    point.k1 = 1.0 / rho;
    point.k2 = 0.0;
    point.d1 = {-std::cos(phi), -std::sin(phi), 0.0};
    point.d2 = {0.0, 0.0, 1.0};
  } else {  // lower plane y = −ρ, from x = 0 to L
    point.position = {sigma - arc_end, -rho, z};
    point.normal = {0.0, -1.0, 0.0};
  }
  // The surface unrolls isometrically onto [0, total] × [−h, h]: geodesic border distance.
  point.boundary_distance = std::min({kHalfHeight - std::abs(z), sigma, total - sigma});
  return point;
}

}  // namespace

bool has_parameter_square(Shape shape) {
  return shape == Shape::FoldedRectangle || shape == Shape::SinCosSurface ||
         shape == Shape::ExpSurface || shape == Shape::CylinderPlanes;
}

SurfacePoint parameter_square_point(Shape shape, double u, double v, const SampleOptions& options) {
  switch (shape) {
    case Shape::FoldedRectangle:
      return folded_rectangle_point(u, v, options.fold_angle_degrees);
    case Shape::SinCosSurface: {  // z = sin(3x) + cos(y) on [0, 1]²
      const double x = u, y = v;
      SurfacePoint point = graph_point(x, y, std::sin(3 * x) + std::cos(y), 3 * std::cos(3 * x),
                                       -std::sin(y), -9 * std::sin(3 * x), 0.0, -std::cos(y));
      point.boundary_distance = square_border_distance(x, y, 0.0, 1.0);
      return point;
    }
    case Shape::ExpSurface: {  // z = exp(−x²) + exp(−y²) on [−½, ½]²
      const double x = u - 0.5, y = v - 0.5;
      const double ex = std::exp(-x * x), ey = std::exp(-y * y);
      SurfacePoint point = graph_point(x, y, ex + ey, -2 * x * ex, -2 * y * ey,
                                       (4 * x * x - 2) * ex, 0.0, (4 * y * y - 2) * ey);
      point.boundary_distance = square_border_distance(x, y, -0.5, 0.5);
      return point;
    }
    case Shape::CylinderPlanes:
      return cylinder_planes_point(u, v);
    default:
      throw std::logic_error("parameter_square_point: shape has no parameter square");
  }
}

std::vector<LineSegment> parameter_square_sharp_edges(Shape shape, const SampleOptions& options) {
  if (shape == Shape::FoldedRectangle && options.fold_angle_degrees > 0.0)
    return {{{0.0, -1.0, 0.0}, {0.0, 1.0, 0.0}}};  // the fold, along y
  return {};
}

}  // namespace vcm::detail
