// src/sample/implicit_shapes.cpp — the seven implicit shapes of `vcm sample` (ellipsoid, tanglecube,
// implicit torus, open cylinder, saddle, paraboloid, cassini): their equations, clipping boxes and
// border curves, and their normalised samples with ground truth for sample_shape().
//
// In: a shape, a count and a seed. Out: SurfacePoints scaled about the barycentre of the samples
// so that the farthest one is at distance 1 (curvatures and border distances rescaled with them),
// plus the centre and scale used. Equations and boxes: docs/ground_truth.md.
#include "vcm/sample/implicit_surface.h"

#include "sample/sample_support.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

namespace vcm {
namespace {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

// Ellipsoid semi-axes; the smallest radius of curvature is c²/a ≈ 0.2 at (±a, 0, 0).
constexpr double kEllipsoidA = 1.0, kEllipsoidB = 0.7, kEllipsoidC = 0.45;
// Tanglecube x⁴ − 5x² + y⁴ − 5y² + z⁴ − 5z² + c = 0: with c = 11.8 the classic quartic of genus 5
// (∫K dA = −16π, checked by Monte Carlo), with saddle regions around its tunnels; every coordinate is bounded by the root of s⁴ − 5s² − 0.7 = 0, |s| <= 2.2663.
constexpr double kTanglecubeConstant = 11.8;
constexpr double kTanglecubeHalfSide = 2.35;
// Implicit torus: major radius a (distance from the z axis to the tube's centre), tube radius b.
constexpr double kTorusA = 1.0, kTorusB = 0.4;
// Open cylinder x² + y² = ρ², cut at |z| <= 1.2 ρ and x <= 0.6 ρ (a 254° sector, not a full tube,
// so that the border has straight sides as well as arcs).
constexpr double kCylinderRho = 1.0, kCylinderHalfHeight = 1.2, kCylinderCut = 0.6;
// Cassini surface ((x − a)² + r²)((x + a)² + r²) = b⁴, r² = y² + z², revolved about the x axis:
// with a < b < √2 a one closed peanut whose waist (x = 0, r² = b² − a²) is a ring of saddle points.
constexpr double kCassiniA = 1.0, kCassiniB = 1.1;

ImplicitSurface ellipsoid() {
  const Vector3 inverse_squares(1.0 / (kEllipsoidA * kEllipsoidA), 1.0 / (kEllipsoidB * kEllipsoidB),
                                1.0 / (kEllipsoidC * kEllipsoidC));
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) { return x.cwiseProduct(x).dot(inverse_squares) - 1.0; };
  surface.gradient = [=](const Vector3& x) -> Vector3 { return 2.0 * x.cwiseProduct(inverse_squares); };
  surface.hessian = [=](const Vector3&) -> Matrix3 { return (2.0 * inverse_squares).asDiagonal(); };
  surface.box_max = 1.05 * Vector3(kEllipsoidA, kEllipsoidB, kEllipsoidC);
  surface.box_min = -surface.box_max;
  return surface;
}

ImplicitSurface tanglecube() {
  ImplicitSurface surface;
  surface.value = [](const Vector3& x) {
    const Eigen::Array3d s = x.array().square();
    return (s.square() - 5.0 * s).sum() + kTanglecubeConstant;
  };
  surface.gradient = [](const Vector3& x) -> Vector3 {
    return (4.0 * x.array().cube() - 10.0 * x.array()).matrix();
  };
  surface.hessian = [](const Vector3& x) -> Matrix3 {
    return (12.0 * x.array().square() - 10.0).matrix().asDiagonal();
  };
  surface.box_max = Vector3::Constant(kTanglecubeHalfSide);
  surface.box_min = -surface.box_max;
  return surface;
}

/// (|x|² + a² − b²)² − 4a²(x² + y²): negative inside the tube (at (a, 0, 0) it is (2a² − b²)² − 4a⁴).
ImplicitSurface implicit_torus() {
  const double a2 = kTorusA * kTorusA, offset = a2 - kTorusB * kTorusB;
  const Matrix3 planar = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) {
    const double s = x.squaredNorm() + offset;
    return s * s - 4.0 * a2 * (x.x() * x.x() + x.y() * x.y());
  };
  surface.gradient = [=](const Vector3& x) -> Vector3 {
    return 4.0 * (x.squaredNorm() + offset) * x - 8.0 * a2 * (planar * x);
  };
  surface.hessian = [=](const Vector3& x) -> Matrix3 {
    return 8.0 * x * x.transpose() + 4.0 * (x.squaredNorm() + offset) * Matrix3::Identity() - 8.0 * a2 * planar;
  };
  const double reach = kTorusA + kTorusB;
  surface.box_max = Vector3(reach, reach, kTorusB) + Vector3::Constant(0.1);
  surface.box_min = -surface.box_max;
  return surface;
}

ImplicitSurface open_cylinder() {
  const double rho = kCylinderRho, height = kCylinderHalfHeight * rho, cut = kCylinderCut * rho;
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) { return x.x() * x.x() + x.y() * x.y() - rho * rho; };
  surface.gradient = [](const Vector3& x) -> Vector3 { return {2.0 * x.x(), 2.0 * x.y(), 0.0}; };
  surface.hessian = [](const Vector3&) -> Matrix3 { return Eigen::Vector3d(2.0, 2.0, 0.0).asDiagonal(); };
  surface.box_min = Vector3(-1.1 * rho, -1.1 * rho, -height);
  surface.box_max = Vector3(cut, 1.1 * rho, height);
  // The border: the arcs x ≤ cut at z = ±height, and the lines x = cut, y = ±√(ρ² − cut²).
  const double start = std::acos(cut / rho), side = std::sqrt(rho * rho - cut * cut);
  for (const double z : {-height, height})
    surface.border.push_back({[=](double phi) { return Vector3(rho * std::cos(phi), rho * std::sin(phi), z); },
                              start, 2.0 * detail::kPi - start});
  for (const double y : {-side, side})
    surface.border.push_back({[=](double z) { return Vector3(cut, y, z); }, -height, height});
  return surface;
}

/// z = f(x, y) as F = z − f: ∇F = (−f_x, −f_y, 1) points to the +z side.
ImplicitSurface quadratic_graph(double yy_sign) {
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) { return x.z() - 0.5 * (x.x() * x.x() + yy_sign * x.y() * x.y()); };
  surface.gradient = [=](const Vector3& x) -> Vector3 { return {-x.x(), -yy_sign * x.y(), 1.0}; };
  surface.hessian = [=](const Vector3&) -> Matrix3 { return Eigen::Vector3d(-1.0, -yy_sign, 0.0).asDiagonal(); };
  return surface;
}

/// z = (x² − y²)/2 over |x|, |y| <= 1 (z stays within ±½, inside the box's z range).
ImplicitSurface saddle() {
  ImplicitSurface surface = quadratic_graph(-1.0);
  surface.box_min = Vector3(-1.0, -1.0, -0.6);
  surface.box_max = Vector3(1.0, 1.0, 0.6);
  for (const double side : {-1.0, 1.0}) {
    surface.border.push_back({[=](double y) { return Vector3(side, y, 0.5 * (1.0 - y * y)); }, -1.0, 1.0});
    surface.border.push_back({[=](double x) { return Vector3(x, side, 0.5 * (x * x - 1.0)); }, -1.0, 1.0});
  }
  return surface;
}

/// z = (x² + y²)/2 over the disc x² + y² <= 1, which is the box face z = ½ cutting the graph.
ImplicitSurface paraboloid() {
  ImplicitSurface surface = quadratic_graph(1.0);
  surface.box_min = Vector3(-1.1, -1.1, -0.1);
  surface.box_max = Vector3(1.1, 1.1, 0.5);
  surface.border.push_back({[](double phi) { return Vector3(std::cos(phi), std::sin(phi), 0.5); }, 0.0,
                            2.0 * detail::kPi});
  return surface;
}

/// ((x − a)² + r²)((x + a)² + r²) − b⁴ = (|x|² + a²)² − 4a²x² − b⁴, r² = y² + z²: negative inside
/// (a⁴ − b⁴ < 0 at the origin), so ∇F points outward.
ImplicitSurface cassini() {
  const double a2 = kCassiniA * kCassiniA, b2 = kCassiniB * kCassiniB, b4 = b2 * b2;
  const Matrix3 axial = Eigen::Vector3d(1.0, 0.0, 0.0).asDiagonal();
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) {
    const double s = x.squaredNorm() + a2;
    return s * s - 4.0 * a2 * x.x() * x.x() - b4;
  };
  surface.gradient = [=](const Vector3& x) -> Vector3 {
    return 4.0 * (x.squaredNorm() + a2) * x - 8.0 * a2 * (axial * x);
  };
  surface.hessian = [=](const Vector3& x) -> Matrix3 {
    return 8.0 * x * x.transpose() + 4.0 * (x.squaredNorm() + a2) * Matrix3::Identity() - 8.0 * a2 * axial;
  };
  // The profile r²(x) = √(b⁴ + 4a²x²) − x² − a² meets the axis at x² = a² + b² and is largest,
  // r² = b⁴ / (4a²), at x² = a² − b⁴ / (4a²) (b < √2 a), so |x| <= √(a² + b²) ≈ 1.4866 and
  // r <= b² / (2a) = 0.605; the box adds 0.1 on every side, as the torus's does.
  const double reach = std::sqrt(a2 + b2), girth = b2 / (2.0 * kCassiniA);
  surface.box_max = Vector3(reach, girth, girth) + Vector3::Constant(0.1);
  surface.box_min = -surface.box_max;
  return surface;
}

}  // namespace

bool is_implicit_shape(Shape shape) {
  switch (shape) {
    case Shape::Ellipsoid:
    case Shape::Tanglecube:
    case Shape::ImplicitTorus:
    case Shape::OpenCylinder:
    case Shape::Saddle:
    case Shape::Paraboloid:
    case Shape::Cassini:
      return true;
    default:
      return false;
  }
}

ImplicitSurface implicit_shape_surface(Shape shape) {
  switch (shape) {
    case Shape::Ellipsoid:
      return ellipsoid();
    case Shape::Tanglecube:
      return tanglecube();
    case Shape::ImplicitTorus:
      return implicit_torus();
    case Shape::OpenCylinder:
      return open_cylinder();
    case Shape::Saddle:
      return saddle();
    case Shape::Paraboloid:
      return paraboloid();
    case Shape::Cassini:
      return cassini();
    default:
      throw std::invalid_argument("implicit_shape_surface: not an implicit shape");
  }
}

namespace detail {

std::vector<SurfacePoint> implicit_shape_points(Shape shape, std::size_t count, unsigned seed,
                                                Eigen::Vector3d& centre, double& scale) {
  const ImplicitSurface surface = implicit_shape_surface(shape);
  const Points raw = sample_implicit_surface(surface, count, seed);
  // Normalisation: about the barycentre of the noise-free samples, farthest sample at distance 1
  // (the survey protocol's unit ball); a single point is only translated.
  centre = count > 0 ? Eigen::Vector3d(raw.colwise().mean().transpose()) : Eigen::Vector3d::Zero();
  double farthest = 0.0;
  for (Eigen::Index i = 0; i < raw.rows(); ++i)
    farthest = std::max(farthest, (raw.row(i).transpose() - centre).norm());
  scale = farthest > 0.0 ? farthest : 1.0;

  const Eigen::VectorXd border = border_distances(surface, raw);  // +inf when closed
  std::vector<SurfacePoint> points(count);
  for (std::size_t k = 0; k < count; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::Vector3d x = raw.row(i).transpose();
    const ImplicitGroundTruth truth = implicit_ground_truth(surface, x);
    SurfacePoint& point = points[k];
    point.position = (x - centre) / scale;
    point.normal = truth.normal;  // directions do not change under a similarity
    point.k1 = truth.k1 * scale;  // lengths divide by the scale, curvatures multiply
    point.k2 = truth.k2 * scale;
    point.d1 = truth.d1;
    point.d2 = truth.d2;
    point.boundary_distance = border(i) / scale;
  }
  return points;
}

}  // namespace detail
}  // namespace vcm
