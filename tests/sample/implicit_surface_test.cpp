// tests/sample/implicit_surface_test.cpp — implicit_ground_truth() against closed forms (sphere,
// cylinder, torus), the area-uniform shell sampler against known areas, and the seven implicit
// shapes of sample_shape() against equations, boxes, derivatives and curvature formulas written
// here independently (finite differences, Goldman's formulas for K and H), plus the noise models.
#include "vcm/sample/implicit_surface.h"
#include "vcm/sample/read_triangle_mesh.h"
#include "vcm/sample/sample_mesh.h"
#include "vcm/sample/sample_shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace vcm {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Function = std::function<double(const Vector3&)>;

Vector3 row(const Points& points, Eigen::Index i) { return points.row(i).transpose(); }

/// |a · b| / (|a| |b|) close to 1: the same line, either sign.
void expect_parallel(const Vector3& a, const Vector3& b, double tolerance) {
  EXPECT_NEAR(std::abs(a.normalized().dot(b.normalized())), 1.0, tolerance) << a.transpose() << " vs " << b.transpose();
}

ImplicitSurface sphere_surface(double rho) {
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) { return x.squaredNorm() - rho * rho; };
  surface.gradient = [](const Vector3& x) -> Vector3 { return 2.0 * x; };
  surface.hessian = [](const Vector3&) -> Matrix3 { return 2.0 * Matrix3::Identity(); };
  surface.box_min = Vector3::Constant(-1.1 * rho);
  surface.box_max = Vector3::Constant(1.1 * rho);
  return surface;
}

/// The torus around z written out here (not the library's): F = (|x|² + a² − b²)² − 4a²(x² + y²).
ImplicitSurface torus_surface(double a, double b) {
  ImplicitSurface surface;
  surface.value = [=](const Vector3& x) {
    const double s = x.squaredNorm() + a * a - b * b;
    return s * s - 4 * a * a * (x.x() * x.x() + x.y() * x.y());
  };
  surface.gradient = [=](const Vector3& x) -> Vector3 {
    const double s = x.squaredNorm() + a * a - b * b;
    return {4 * s * x.x() - 8 * a * a * x.x(), 4 * s * x.y() - 8 * a * a * x.y(), 4 * s * x.z()};
  };
  surface.hessian = [=](const Vector3& x) -> Matrix3 {
    const double s = x.squaredNorm() + a * a - b * b;
    Matrix3 h = 8 * x * x.transpose() + 4 * s * Matrix3::Identity();
    h(0, 0) -= 8 * a * a;
    h(1, 1) -= 8 * a * a;
    return h;
  };
  surface.box_min = Vector3(-(a + b) - 0.1, -(a + b) - 0.1, -b - 0.1);
  surface.box_max = -surface.box_min;
  return surface;
}

TEST(ImplicitGroundTruth, SphereIsUmbilicWithPlusOneOverRadius) {
  const double rho = 0.7;
  const ImplicitSurface sphere = sphere_surface(rho);
  std::mt19937 generator(3);
  std::normal_distribution<double> gaussian;
  for (int k = 0; k < 100; ++k) {
    const Vector3 n = Vector3(gaussian(generator), gaussian(generator), gaussian(generator)).normalized();
    const ImplicitGroundTruth truth = implicit_ground_truth(sphere, rho * n);
    EXPECT_LT((truth.normal - n).norm(), 1e-15);
    EXPECT_NEAR(truth.k1, 1 / rho, 1e-12);
    EXPECT_NEAR(truth.k2, 1 / rho, 1e-12);
    EXPECT_TRUE(truth.d1.array().isNaN().all());  // umbilic
    EXPECT_TRUE(truth.d2.array().isNaN().all());
  }
}

TEST(ImplicitGroundTruth, CylinderCurvesAlongTheCircleOnly) {
  const double rho = 0.35;
  ImplicitSurface cylinder;
  cylinder.value = [=](const Vector3& x) { return x.x() * x.x() + x.y() * x.y() - rho * rho; };
  cylinder.gradient = [](const Vector3& x) -> Vector3 { return {2 * x.x(), 2 * x.y(), 0}; };
  cylinder.hessian = [](const Vector3&) -> Matrix3 { return Vector3(2, 2, 0).asDiagonal(); };
  for (double phi = 0.05; phi < 2 * kPi; phi += 0.3) {
    const Vector3 point(rho * std::cos(phi), rho * std::sin(phi), 0.4 * std::sin(3 * phi));
    const ImplicitGroundTruth truth = implicit_ground_truth(cylinder, point);
    EXPECT_LT((truth.normal - Vector3(std::cos(phi), std::sin(phi), 0)).norm(), 1e-15);
    EXPECT_NEAR(truth.k1, 1 / rho, 1e-12);
    EXPECT_NEAR(truth.k2, 0.0, 1e-12);
    expect_parallel(truth.d1, Vector3(-std::sin(phi), std::cos(phi), 0), 1e-12);  // along the circle
    expect_parallel(truth.d2, Vector3::UnitZ(), 1e-12);                            // along the axis
    EXPECT_NEAR(truth.d1.norm(), 1.0, 1e-15);
    EXPECT_LT((truth.normal.cross(truth.d1) - truth.d2).norm(), 1e-15);  // right-handed (n, d1, d2)
  }
}

TEST(ImplicitGroundTruth, TorusEquatorsAndTopCircle) {
  for (const auto& [a, b] : {std::pair{1.0, 0.4}, std::pair{2.0, 0.5}}) {
    SCOPED_TRACE("a = " + std::to_string(a) + ", b = " + std::to_string(b));
    const ImplicitSurface torus = torus_surface(a, b);
    for (double angle = 0.1; angle < 2 * kPi; angle += 0.7) {
      const Vector3 radial(std::cos(angle), std::sin(angle), 0), parallel(-std::sin(angle), std::cos(angle), 0);
      struct Case {
        Vector3 point, normal;
        double k1, k2;
        Vector3 d1, d2;
      };
      const Case cases[] = {
          {(a + b) * radial, radial, 1 / b, 1 / (a + b), Vector3::UnitZ(), parallel},   // outer equator
          {(a - b) * radial, -radial, 1 / b, -1 / (a - b), Vector3::UnitZ(), parallel},  // inner equator
          {a * radial + b * Vector3::UnitZ(), Vector3::UnitZ(), 1 / b, 0.0, radial, parallel},  // top circle
      };
      for (const Case& c : cases) {
        const ImplicitGroundTruth truth = implicit_ground_truth(torus, c.point);
        EXPECT_LT((truth.normal - c.normal).norm(), 1e-12);
        EXPECT_NEAR(truth.k1, c.k1, 1e-9);
        EXPECT_NEAR(truth.k2, c.k2, 1e-9);
        expect_parallel(truth.d1, c.d1, 1e-12);
        expect_parallel(truth.d2, c.d2, 1e-12);
      }
    }
  }
  // The library's implicit-torus (a = 1, b = 0.4) gives the same at the outer equator.
  const ImplicitGroundTruth library = implicit_ground_truth(implicit_shape_surface(Shape::ImplicitTorus), {0, 1.4, 0});
  EXPECT_NEAR(library.k1, 1 / 0.4, 1e-9);
  EXPECT_NEAR(library.k2, 1 / 1.4, 1e-9);
}

TEST(ImplicitGroundTruth, ZeroGradientThrows) {
  EXPECT_THROW((void)implicit_ground_truth(sphere_surface(1.0), Vector3::Zero()), std::invalid_argument);
}

TEST(SampleImplicitSurface, SphereCapHasArchimedesFraction) {
  // Uniform by area: the cap z > h of a sphere of radius ρ holds (1 − h/ρ)/2 of the area.
  const double rho = 0.8;
  const std::size_t count = 40000;
  const Points points = sample_implicit_surface(sphere_surface(rho), count, 7);
  ASSERT_EQ(points.rows(), static_cast<Eigen::Index>(count));
  for (const double h : {-0.6, 0.0, 0.5, 0.9}) {
    int above = 0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) above += points(i, 2) > h * rho ? 1 : 0;
    const double expected = (1 - h) / 2;
    EXPECT_NEAR(above / double(count), expected, 4 * std::sqrt(expected * (1 - expected) / count)) << h;
  }
  for (Eigen::Index i = 0; i < points.rows(); ++i) ASSERT_NEAR(row(points, i).norm(), rho, 1e-12 * rho);
}

TEST(SampleImplicitSurface, OpenPatchIsNotThinnedAtTheBorder) {
  // z = (x² + y²)/2 cut by the box face z = ½: the disc r <= 1. The area within radius r is
  // (2π/3)((1 + r²)^{3/2} − 1); the strip 0.99 <= r <= 1 next to the border must hold its share.
  ImplicitSurface paraboloid;
  paraboloid.value = [](const Vector3& x) { return x.z() - 0.5 * (x.x() * x.x() + x.y() * x.y()); };
  paraboloid.gradient = [](const Vector3& x) -> Vector3 { return {-x.x(), -x.y(), 1}; };
  paraboloid.hessian = [](const Vector3&) -> Matrix3 { return Vector3(-1, -1, 0).asDiagonal(); };
  paraboloid.box_min = Vector3(-1.1, -1.1, -0.1);
  paraboloid.box_max = Vector3(1.1, 1.1, 0.5);
  const std::size_t count = 100000;
  const Points points = sample_implicit_surface(paraboloid, count, 3);
  const auto area = [](double r) { return 2 * kPi / 3 * (std::pow(1 + r * r, 1.5) - 1); };
  for (const auto& [low, high] : {std::pair{0.0, 0.5}, std::pair{0.99, 1.0}, std::pair{0.999, 1.0}}) {
    int inside = 0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const double r = std::hypot(points(i, 0), points(i, 1));
      inside += r >= low && r <= high ? 1 : 0;
    }
    const double expected = (area(high) - area(low)) / area(1.0);
    EXPECT_NEAR(inside / double(count), expected, 4 * std::sqrt(expected * (1 - expected) / count))
        << low << " <= r <= " << high;
  }
}

TEST(SampleImplicitSurface, DeterministicForASeed) {
  const ImplicitSurface torus = torus_surface(1.0, 0.3);
  EXPECT_EQ(sample_implicit_surface(torus, 500, 11), sample_implicit_surface(torus, 500, 11));
  EXPECT_NE(sample_implicit_surface(torus, 500, 11), sample_implicit_surface(torus, 500, 12));
  EXPECT_EQ(sample_implicit_surface(torus, 0, 11).rows(), 0);
}

TEST(SampleImplicitSurface, BadSurfacesThrow) {
  ImplicitSurface empty;
  EXPECT_THROW((void)sample_implicit_surface(empty, 10, 1), std::invalid_argument);
  ImplicitSurface flat_box = sphere_surface(1.0);
  flat_box.box_max.z() = flat_box.box_min.z();
  EXPECT_THROW((void)sample_implicit_surface(flat_box, 10, 1), std::invalid_argument);
  ImplicitSurface missed = sphere_surface(1.0);  // the box holds none of the sphere
  missed.box_min = Vector3::Constant(-0.1);
  missed.box_max = Vector3::Constant(0.1);
  EXPECT_THROW((void)sample_implicit_surface(missed, 1, 1), std::runtime_error);
}

// The seven shapes, written out again here: F, the clipping box and the orientation of ∇F.
struct ShapeCase {
  Shape shape;
  Function value;
  Vector3 box_min, box_max;
  bool open;
};

std::vector<ShapeCase> shape_cases() {
  const auto square = [](double s) { return s * s; };
  return {
      {Shape::Ellipsoid,
       [=](const Vector3& x) { return square(x.x()) + square(x.y() / 0.7) + square(x.z() / 0.45) - 1; },
       -1.05 * Vector3(1, 0.7, 0.45), 1.05 * Vector3(1, 0.7, 0.45), false},
      {Shape::Tanglecube,
       [=](const Vector3& x) {
         double sum = 11.8;
         for (int k = 0; k < 3; ++k) sum += std::pow(x[k], 4) - 5 * square(x[k]);
         return sum;
       },
       Vector3::Constant(-2.35), Vector3::Constant(2.35), false},
      {Shape::ImplicitTorus,
       [=](const Vector3& x) { return square(x.squaredNorm() + 1 - 0.16) - 4 * (square(x.x()) + square(x.y())); },
       Vector3(-1.5, -1.5, -0.5), Vector3(1.5, 1.5, 0.5), false},
      {Shape::OpenCylinder, [=](const Vector3& x) { return square(x.x()) + square(x.y()) - 1; },
       Vector3(-1.1, -1.1, -1.2), Vector3(0.6, 1.1, 1.2), true},
      {Shape::Saddle, [=](const Vector3& x) { return x.z() - 0.5 * (square(x.x()) - square(x.y())); },
       Vector3(-1, -1, -0.6), Vector3(1, 1, 0.6), true},
      {Shape::Paraboloid, [=](const Vector3& x) { return x.z() - 0.5 * (square(x.x()) + square(x.y())); },
       Vector3(-1.1, -1.1, -0.1), Vector3(1.1, 1.1, 0.5), true},
      // a = 1, b = 1.1: |x| <= √(a² + b²), √(y² + z²) <= b²/(2a) = 0.605, plus 0.1.
      {Shape::Cassini,
       [=](const Vector3& x) {
         const double r2 = square(x.y()) + square(x.z());
         return (square(x.x() - 1) + r2) * (square(x.x() + 1) + r2) - std::pow(1.1, 4);
       },
       -Vector3(std::sqrt(2.21) + 0.1, 0.705, 0.705), Vector3(std::sqrt(2.21) + 0.1, 0.705, 0.705), false},
  };
}

Vector3 finite_difference_gradient(const Function& f, const Vector3& x, double h) {
  Vector3 g;
  for (int k = 0; k < 3; ++k) g[k] = (f(x + h * Vector3::Unit(k)) - f(x - h * Vector3::Unit(k))) / (2 * h);
  return g;
}

Matrix3 finite_difference_hessian(const Function& f, const Vector3& x, double h) {
  Matrix3 hessian;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vector3 a = h * Vector3::Unit(i), b = h * Vector3::Unit(j);
      hessian(i, j) = (f(x + a + b) - f(x + a - b) - f(x - a + b) + f(x - a - b)) / (4 * h * h);
    }
  return hessian;
}

TEST(ImplicitShapes, LibraryDefinitionsMatchTheEquationsAndTheirDerivatives) {
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const ShapeCase& c : shape_cases()) {
    SCOPED_TRACE(shape_names()[static_cast<std::size_t>(c.shape)]);
    ASSERT_TRUE(is_implicit_shape(c.shape));
    const ImplicitSurface surface = implicit_shape_surface(c.shape);
    EXPECT_LT((surface.box_min - c.box_min).norm(), 1e-15);
    EXPECT_LT((surface.box_max - c.box_max).norm(), 1e-15);
    EXPECT_EQ(!surface.border.empty(), c.open);
    for (int k = 0; k < 50; ++k) {
      Vector3 x;
      for (int axis = 0; axis < 3; ++axis) x[axis] = c.box_min[axis] + (c.box_max - c.box_min)[axis] * unit(generator);
      const double scale = 1 + std::abs(c.value(x));
      EXPECT_NEAR(surface.value(x), c.value(x), 1e-12 * scale);
      const Vector3 gradient = finite_difference_gradient(c.value, x, 1e-5);
      EXPECT_LT((surface.gradient(x) - gradient).norm(), 1e-6 * (1 + gradient.norm()));
      const Matrix3 hessian = finite_difference_hessian(c.value, x, 1e-4);
      EXPECT_LT((surface.hessian(x) - hessian).norm(), 1e-5 * (1 + hessian.norm()));
    }
  }
  EXPECT_FALSE(is_implicit_shape(Shape::Torus));
  EXPECT_THROW((void)implicit_shape_surface(Shape::Sphere), std::invalid_argument);
}

/// Brute force: the distance from x to the border of an open shape (raw units), from the border
/// curves written out here: dense parameter samples, then a golden-section refinement.
double border_distance(Shape shape, const Vector3& x) {
  std::vector<std::function<Vector3(double)>> curves;
  std::vector<std::pair<double, double>> ranges;
  if (shape == Shape::Paraboloid) {  // the circle r = 1, z = ½: closed form
    return std::hypot(std::hypot(x.x(), x.y()) - 1, x.z() - 0.5);
  } else if (shape == Shape::Saddle) {
    for (const double s : {-1.0, 1.0}) {
      curves.push_back([=](double t) { return Vector3(s, t, 0.5 * (1 - t * t)); });
      curves.push_back([=](double t) { return Vector3(t, s, 0.5 * (t * t - 1)); });
      ranges.insert(ranges.end(), 2, {-1.0, 1.0});
    }
  } else {  // open cylinder: arcs x <= 0.6 at z = ±1.2, lines x = 0.6, y = ±0.8
    const double start = std::acos(0.6);
    for (const double z : {-1.2, 1.2}) {
      curves.push_back([=](double t) { return Vector3(std::cos(t), std::sin(t), z); });
      ranges.push_back({start, 2 * kPi - start});
    }
    for (const double y : {-0.8, 0.8}) {
      curves.push_back([=](double t) { return Vector3(0.6, y, t); });
      ranges.push_back({-1.2, 1.2});
    }
  }
  double best = 1e9;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto distance = [&](double t) { return (curves[c](t) - x).norm(); };
    const auto [t0, t1] = ranges[c];
    const int samples = 4000;
    int arg = 0;
    for (int k = 0; k <= samples; ++k)
      if (distance(t0 + (t1 - t0) * k / samples) < distance(t0 + (t1 - t0) * arg / samples)) arg = k;
    double lo = t0 + (t1 - t0) * std::max(arg - 1, 0) / samples, hi = t0 + (t1 - t0) * std::min(arg + 1, samples) / samples;
    const double golden = (std::sqrt(5.0) - 1) / 2;
    for (int step = 0; step < 100; ++step) {
      const double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
      (distance(a) < distance(b) ? hi : lo) = distance(a) < distance(b) ? b : a;
    }
    best = std::min(best, distance(0.5 * (lo + hi)));
  }
  return best;
}

TEST(ImplicitShapes, SamplesLieOnTheSurfaceInTheBoxWithTheirGroundTruth) {
  for (const ShapeCase& c : shape_cases()) {
    const std::string name = shape_names()[static_cast<std::size_t>(c.shape)];
    SCOPED_TRACE(name);
    const std::size_t count = 3000;
    const GroundTruthSample sample = sample_shape(c.shape, count, {.seed = 4});
    ASSERT_EQ(sample.positions.rows(), static_cast<Eigen::Index>(count));
    EXPECT_EQ(sample.positions, sample.surface_points);  // no noise asked
    EXPECT_TRUE(sample.sharp_edges.empty());
    // Normalised: barycentre at 0, farthest point at distance 1.
    EXPECT_LT(sample.surface_points.colwise().mean().norm(), 1e-14);
    EXPECT_NEAR(sample.surface_points.rowwise().norm().maxCoeff(), 1.0, 1e-14);
    const double scale = sample.normalisation_scale;
    const Vector3 centre = sample.normalisation_centre;
    const double diagonal = (c.box_max - c.box_min).norm();
    const auto to_raw = [&](Eigen::Index i) -> Vector3 { return centre + scale * row(sample.surface_points, i); };
    for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
      const Vector3 x = to_raw(i);
      const Vector3 gradient = finite_difference_gradient(c.value, x, 1e-6);
      ASSERT_LT(std::abs(c.value(x)) / gradient.norm(), 1e-12 * diagonal) << i;  // on F = 0
      ASSERT_TRUE((x.array() >= c.box_min.array() - 1e-12).all() && (x.array() <= c.box_max.array() + 1e-12).all()) << i;
      const Vector3 n = row(sample.normals, i);
      ASSERT_NEAR(n.norm(), 1.0, 1e-14);
      ASSERT_GT(n.dot(gradient.normalized()), 1 - 1e-8) << i;  // n = ∇F/|∇F|: outward, or +z for graphs
      EXPECT_TRUE(std::isinf(sample.feature_distances(i)));
      if (!c.open) {
        EXPECT_TRUE(std::isinf(sample.boundary_distances(i)));
      } else if (i % 30 == 0) {
        EXPECT_NEAR(sample.boundary_distances(i) * scale, border_distance(c.shape, x), 1e-10) << i;
      }
      if (i % 10 != 0) continue;
      // Curvatures (raw units: κ / scale) against Goldman's formulas on a finite-difference
      // Hessian: K = −det[[H, g], [gᵀ, 0]] / |g|⁴ and κ1 + κ2 = (|g|² tr H − gᵀ H g) / |g|³.
      const Matrix3 hessian = finite_difference_hessian(c.value, x, 1e-4);
      const double g = gradient.norm();
      Eigen::Matrix4d bordered = Eigen::Matrix4d::Zero();
      bordered.topLeftCorner<3, 3>() = hessian;
      bordered.topRightCorner<3, 1>() = gradient;
      bordered.bottomLeftCorner<1, 3>() = gradient.transpose();
      const double gaussian = -bordered.determinant() / std::pow(g, 4);
      const double sum = (g * g * hessian.trace() - gradient.dot(hessian * gradient)) / std::pow(g, 3);
      const double k1 = sample.curvatures(i, 0) / scale, k2 = sample.curvatures(i, 1) / scale;
      const double tolerance = 1e-5 * (1 + std::abs(k1));
      EXPECT_GE(std::abs(k1), std::abs(k2));
      EXPECT_NEAR(k1 * k2, gaussian, tolerance * (1 + std::abs(k1))) << i;
      EXPECT_NEAR(k1 + k2, sum, tolerance) << i;
      const Vector3 d1 = row(sample.first_directions, i), d2 = row(sample.second_directions, i);
      if (!d1.allFinite()) {
        EXPECT_NEAR(std::abs(k1), std::abs(k2), 1e-8 * std::abs(k1));
        continue;
      }
      EXPECT_NEAR(d1.dot(n), 0.0, 1e-12);
      EXPECT_NEAR(d2.dot(n), 0.0, 1e-12);
      EXPECT_NEAR(d1.dot(d2), 0.0, 1e-12);
      EXPECT_NEAR(d1.dot(hessian * d1) / g, k1, tolerance);  // normal curvature along d1
      EXPECT_NEAR(d2.dot(hessian * d2) / g, k2, tolerance);
      EXPECT_NEAR(d1.dot(hessian * d2) / g, 0.0, tolerance);
    }
  }
}

/// The ellipsoid x² + (y/b)² + (z/c)² = 1 parametrised by X(θ, φ) = (cos θ, b sin θ cos φ,
/// c sin θ sin φ); the area of the part with |cos θ| in [u0, u1], by the midpoint rule.
double ellipsoid_area(double b, double c, double u0, double u1) {
  const int steps = 1000;
  double area = 0;
  for (int i = 0; i < steps; ++i) {
    const double theta = kPi * (i + 0.5) / steps;
    if (std::abs(std::cos(theta)) < u0 || std::abs(std::cos(theta)) > u1) continue;
    for (int j = 0; j < steps; ++j) {
      const double phi = 2 * kPi * (j + 0.5) / steps;
      const Vector3 x_theta(-std::sin(theta), b * std::cos(theta) * std::cos(phi), c * std::cos(theta) * std::sin(phi));
      const Vector3 x_phi(0, -b * std::sin(theta) * std::sin(phi), c * std::sin(theta) * std::cos(phi));
      area += x_theta.cross(x_phi).norm() * (kPi / steps) * (2 * kPi / steps);
    }
  }
  return area;
}

TEST(ImplicitShapes, EllipsoidIsUniformByAreaAndObeysGaussBonnet) {
  const std::size_t count = 40000;
  const GroundTruthSample sample = sample_shape(Shape::Ellipsoid, count, {.seed = 12});
  const double scale = sample.normalisation_scale;
  const double total = ellipsoid_area(0.7, 0.45, 0.0, 1.0);
  // The two caps |x| > ½ (raw units), a region of known area.
  int caps = 0;
  double curvature_sum = 0, curvature_square_sum = 0;
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 x = sample.normalisation_centre + scale * row(sample.surface_points, i);
    caps += std::abs(x.x()) > 0.5 ? 1 : 0;
    const double gaussian = sample.curvatures(i, 0) * sample.curvatures(i, 1) / (scale * scale);
    curvature_sum += gaussian;
    curvature_square_sum += gaussian * gaussian;
  }
  const double expected = ellipsoid_area(0.7, 0.45, 0.5, 1.0) / total;
  EXPECT_NEAR(caps / double(count), expected, 4 * std::sqrt(expected * (1 - expected) / count));
  // ∫ K dA = 4π: the mean of K over area-uniform points is 4π / area.
  const double mean = curvature_sum / count;
  const double error = std::sqrt((curvature_square_sum / count - mean * mean) / count);
  EXPECT_NEAR(mean * total, 4 * kPi, 4 * error * total);
}

TEST(ImplicitShapes, CassiniWaistIsASaddleOfTheSurfaceOfRevolution) {
  // The profile of the Cassini surface about the x axis, ρ(x)² = g(x) = √(b⁴ + 4a²x²) − x² − a².
  // At x = 0: ρ0 = √(b² − a²), ρ' = 0 (g'(0) = 0), and from (ρ²)'' = 2ρ'² + 2ρρ'' = g'',
  // ρ''(0) = g''(0) / (2ρ0) with g''(0) = 4a²/b² − 2. A surface of revolution with outward normals
  // has κ_meridian = −ρ''/(1 + ρ'²)^{3/2} = −ρ''(0) and κ_parallel = 1/(ρ √(1 + ρ'²)) = 1/ρ0.
  const double a = 1.0, b = 1.1;
  const double rho0 = std::sqrt(b * b - a * a);
  const double rho_second = (4 * a * a / (b * b) - 2) / (2 * rho0);
  const double meridian = -rho_second, parallel = 1 / rho0;  // −1.4247, +2.1822: K < 0
  ASSERT_GT(std::abs(parallel), std::abs(meridian));
  // The profile's second derivative by finite differences agrees (a check on the algebra).
  const auto profile = [=](double x) {
    return std::sqrt(std::sqrt(std::pow(b, 4) + 4 * a * a * x * x) - x * x - a * a);
  };
  const double h = 1e-4;
  EXPECT_NEAR((profile(h) - 2 * profile(0) + profile(-h)) / (h * h), rho_second, 1e-6);

  const ImplicitSurface surface = implicit_shape_surface(Shape::Cassini);
  const Vector3 waist(0, rho0, 0);
  EXPECT_NEAR(surface.value(waist), 0.0, 1e-14);
  const ImplicitGroundTruth truth = implicit_ground_truth(surface, waist);
  EXPECT_LT((truth.normal - Vector3::UnitY()).norm(), 1e-12);
  EXPECT_NEAR(truth.k1, parallel, 1e-9);
  EXPECT_NEAR(truth.k2, meridian, 1e-9);
  EXPECT_LT(truth.k1 * truth.k2, 0.0);
  expect_parallel(truth.d1, Vector3::UnitZ(), 1e-12);  // along the parallel circle
  expect_parallel(truth.d2, Vector3::UnitX(), 1e-12);  // along the meridian
  // The sample has both signs of K: saddles around the waist, convex caps at the ends.
  const GroundTruthSample sample = sample_shape(Shape::Cassini, 3000, {.seed = 6});
  const Eigen::ArrayXd gaussian = sample.curvatures.col(0).array() * sample.curvatures.col(1).array();
  EXPECT_LT(gaussian.minCoeff(), 0.0);
  EXPECT_GT(gaussian.maxCoeff(), 0.0);
}

TEST(ImplicitShapes, DeterministicForASeedAndNoBand) {
  for (const Shape shape : {Shape::Tanglecube, Shape::Saddle}) {
    const GroundTruthSample a = sample_shape(shape, 400, {.noise = 0.01, .seed = 9});
    const GroundTruthSample b = sample_shape(shape, 400, {.noise = 0.01, .seed = 9});
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.curvatures, b.curvatures);
    EXPECT_NE(sample_shape(shape, 400, {.seed = 10}).surface_points, a.surface_points);
    EXPECT_THROW((void)sample_shape(shape, 10, {.band_count = 10}), std::invalid_argument);
  }
}

/// Per coordinate: the mean and standard deviation of positions − surface_points over σ, and the
/// fraction of coordinates within one σ (68.27% for a normal law, 80.5% for the ball model).
struct NoiseStatistics {
  Vector3 mean, deviation;
  double within_one_sigma;
};

NoiseStatistics noise_statistics(const GroundTruthSample& sample, double sigma) {
  const Eigen::MatrixXd offsets = (sample.positions - sample.surface_points) / sigma;
  NoiseStatistics statistics;
  statistics.mean = offsets.colwise().mean().transpose();
  statistics.deviation = ((offsets.rowwise() - statistics.mean.transpose()).colwise().squaredNorm() /
                          double(offsets.rows() - 1)).cwiseSqrt().transpose();
  statistics.within_one_sigma = (offsets.array().abs() < 1.0).cast<double>().mean();
  return statistics;
}

TEST(NoiseModels, GaussianHasTheRequestedDeviationPerCoordinate) {
  const double sigma = 0.01;
  const std::size_t count = 20000;
  const SampleOptions gaussian{.noise = sigma, .noise_model = NoiseModel::Gaussian, .seed = 21};
  for (const Shape shape : {Shape::Tanglecube, Shape::Torus, Shape::Cube}) {
    SCOPED_TRACE(shape_names()[static_cast<std::size_t>(shape)]);
    const GroundTruthSample noisy = sample_shape(shape, count, gaussian);
    EXPECT_EQ(noisy.surface_points, sample_shape(shape, count, {.seed = 21}).surface_points);
    const NoiseStatistics statistics = noise_statistics(noisy, sigma);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(statistics.mean[axis], 0.0, 4 / std::sqrt(double(count)));
      EXPECT_NEAR(statistics.deviation[axis], 1.0, 0.03);  // σ within 3% (its own error is 0.5%)
    }
    EXPECT_NEAR(statistics.within_one_sigma, 0.6827, 0.01);
  }
  // Meshes too: a unit square of two triangles.
  TriangleMesh square;
  square.vertices.resize(4, 3);
  square.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  square.triangles.resize(2, 3);
  square.triangles << 0, 1, 2, 0, 2, 3;
  const NoiseStatistics mesh = noise_statistics(sample_mesh(square, count, gaussian), sigma);
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(mesh.deviation[axis], 1.0, 0.03);
}

TEST(NoiseModels, BallIsTheDefaultAndStaysInTheBall) {
  const double sigma = 0.02;
  const GroundTruthSample by_default = sample_shape(Shape::Saddle, 5000, {.noise = sigma, .seed = 2});
  const GroundTruthSample ball =
      sample_shape(Shape::Saddle, 5000, {.noise = sigma, .noise_model = NoiseModel::Ball, .seed = 2});
  EXPECT_EQ(by_default.positions, ball.positions);
  EXPECT_LE((ball.positions - ball.surface_points).rowwise().norm().maxCoeff(), sigma);
  // Uniform in the ball of radius σ: a coordinate / σ has density (3/4)(1 − t²) on [−1, 1], variance
  // 1/5, so the per-coordinate deviation is σ/√5.
  const NoiseStatistics statistics = noise_statistics(ball, sigma);
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(statistics.deviation[axis], 1 / std::sqrt(5.0), 0.02);
}

TEST(NoiseModels, BallNoiseBitsAreUnchanged) {
  // Values written by the code before the noise models existed (seed 21, torus, noise 0.1): the
  // default model must reproduce them bit for bit.
  const GroundTruthSample sample = sample_shape(Shape::Torus, 3, {.noise = 0.1, .seed = 21});
  const double expected[3][3] = {{0x1.844168dca73e6p-2, -0x1.42f07fb0ea543p+0, 0x1.0cdea50a87058p-4},
                                 {-0x1.86286ecc48c6p-1, -0x1.64812233f5379p-1, -0x1.2bcc9061f571fp-2},
                                 {0x1.0fa840c22cbf2p-2, -0x1.2a3ec998e1654p-1, -0x1.f9a7b5840bbc1p-6}};
  for (int i = 0; i < 3; ++i)
    for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(sample.positions(i, axis), expected[i][axis]) << i << ", " << axis;
}

}  // namespace
}  // namespace vcm
