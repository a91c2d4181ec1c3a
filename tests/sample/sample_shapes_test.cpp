// tests/sample/sample_shapes_test.cpp — sample_shape() against independent references: implicit
// equations of each surface, normals from the gradient of the implicit function, principal
// curvatures and directions from finite differences of a parametrisation written here, and
// distances to sharp edges by brute force.
#include "vcm/sample/sample_icosahedron.h"
#include "vcm/sample/sample_shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

namespace vcm {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vector3 = Eigen::Vector3d;
using Parametrisation = std::function<Vector3(double, double)>;

Vector3 row(const Points& points, Eigen::Index i) { return points.row(i).transpose(); }

/// Fundamental forms of X at (a, b) by central differences, and the checks of sample_shapes.h's
/// convention: κ = eigenvalues of dn, i.e. minus the normal curvature w.r.t. the truth normal.
struct FiniteDifferenceForms {
  Eigen::Matrix<double, 3, 2> jacobian;
  Eigen::Matrix2d first, second;  // I and II (II w.r.t. the given normal)

  FiniteDifferenceForms(const Parametrisation& x, double a, double b, const Vector3& normal) {
    const double h = 1e-4;
    const Vector3 x_a = (x(a + h, b) - x(a - h, b)) / (2 * h);
    const Vector3 x_b = (x(a, b + h) - x(a, b - h)) / (2 * h);
    const Vector3 x_aa = (x(a + h, b) - 2 * x(a, b) + x(a - h, b)) / (h * h);
    const Vector3 x_bb = (x(a, b + h) - 2 * x(a, b) + x(a, b - h)) / (h * h);
    const Vector3 x_ab = (x(a + h, b + h) - x(a + h, b - h) - x(a - h, b + h) + x(a - h, b - h)) / (4 * h * h);
    jacobian << x_a, x_b;
    first = jacobian.transpose() * jacobian;
    second << x_aa.dot(normal), x_ab.dot(normal), x_ab.dot(normal), x_bb.dot(normal);
  }
  /// Tangent coordinates (α, β) of t = α X_a + β X_b.
  [[nodiscard]] Eigen::Vector2d coordinates(const Vector3& t) const {
    return jacobian.colPivHouseholderQr().solve(t);
  }
  /// II(s, t) / √(I(s, s) I(t, t)).
  [[nodiscard]] double second_form(const Vector3& s, const Vector3& t) const {
    const Eigen::Vector2d p = coordinates(s), q = coordinates(t);
    return p.dot(second * q) / std::sqrt(p.dot(first * p) * q.dot(first * q));
  }
  [[nodiscard]] double gaussian() const { return second.determinant() / first.determinant(); }
  [[nodiscard]] double mean() const {  // (EN − 2FM + GL) / (2 (EG − F²))
    return (first(0, 0) * second(1, 1) - 2 * first(0, 1) * second(0, 1) + first(1, 1) * second(0, 0)) /
           (2 * first.determinant());
  }
};

/// Checks κ1, κ2, d1, d2 of row i against the finite-difference forms of X at (a, b).
void expect_curvatures_match(const GroundTruthSample& sample, Eigen::Index i, const Parametrisation& x,
                             double a, double b) {
  SCOPED_TRACE("row " + std::to_string(i));
  const Vector3 normal = row(sample.normals, i);
  const FiniteDifferenceForms forms(x, a, b, normal);
  const double k1 = sample.curvatures(i, 0), k2 = sample.curvatures(i, 1);
  const double scale = 1.0 + std::abs(k1);
  EXPECT_GE(std::abs(k1), std::abs(k2));
  EXPECT_NEAR(k1 * k2, forms.gaussian(), 1e-5 * scale * scale);  // K = κ1 κ2
  EXPECT_NEAR(-(k1 + k2) / 2, forms.mean(), 1e-5 * scale);       // dn = −S
  const Vector3 d1 = row(sample.first_directions, i), d2 = row(sample.second_directions, i);
  if (!d1.allFinite()) {
    EXPECT_NEAR(std::abs(k1), std::abs(k2), 1e-9 * scale);  // NaN only at umbilics
    return;
  }
  EXPECT_NEAR(d1.norm(), 1.0, 1e-12);
  EXPECT_NEAR(d2.norm(), 1.0, 1e-12);
  EXPECT_NEAR(d1.dot(d2), 0.0, 1e-12);
  EXPECT_NEAR(d1.dot(normal), 0.0, 1e-12);
  EXPECT_NEAR(d2.dot(normal), 0.0, 1e-12);
  EXPECT_NEAR(-forms.second_form(d1, d1), k1, 1e-5 * scale);  // normal curvature along d1
  EXPECT_NEAR(-forms.second_form(d2, d2), k2, 1e-5 * scale);
  EXPECT_NEAR(forms.second_form(d1, d2), 0.0, 1e-5 * scale);  // principal: II diagonal
}

/// Expects n = ∇F / |∇F| (outward of F) from central differences of the implicit function F.
void expect_normal_is_gradient(const std::function<double(const Vector3&)>& implicit, const Vector3& p,
                               const Vector3& normal) {
  const double h = 1e-6;
  Vector3 gradient;
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3 step = h * Vector3::Unit(axis);
    gradient[axis] = (implicit(p + step) - implicit(p - step)) / (2 * h);
  }
  EXPECT_NEAR(normal.norm(), 1.0, 1e-12);
  EXPECT_GT(normal.dot(gradient.normalized()), 1.0 - 1e-8);
}

TEST(SampleShapes, NamesRoundTrip) {
  for (const std::string& name : shape_names()) {
    const std::optional<Shape> shape = shape_from_name(name);
    ASSERT_TRUE(shape.has_value()) << name;
    EXPECT_EQ(shape_names()[static_cast<std::size_t>(*shape)], name);
  }
  EXPECT_FALSE(shape_from_name("dodecahedron").has_value());
}

TEST(SampleShapes, SphereLiesOnSurfaceWithUmbilicCurvature) {
  const double radius = 0.7;
  const GroundTruthSample sample = sample_shape(Shape::Sphere, 2000, {.seed = 3, .sphere_radius = radius});
  ASSERT_EQ(sample.positions.rows(), 2000);
  const auto implicit = [&](const Vector3& p) { return p.squaredNorm() - radius * radius; };
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = row(sample.positions, i);
    ASSERT_NEAR(p.norm() - radius, 0.0, 1e-12);
    expect_normal_is_gradient(implicit, p, row(sample.normals, i));
    if (i % 50 != 0) continue;
    const double theta = std::acos(p.z() / radius), phi = std::atan2(p.y(), p.x());
    if (std::sin(theta) < 0.2) continue;  // the parametrisation degenerates at the poles
    const Parametrisation x = [&](double t, double f) -> Vector3 {
      return Vector3(std::sin(t) * std::cos(f), std::sin(t) * std::sin(f), std::cos(t)) * radius;
    };
    expect_curvatures_match(sample, i, x, theta, phi);
    EXPECT_NEAR(sample.curvatures(i, 0), 1.0 / radius, 1e-12);  // outward: +1/ρ
  }
}

TEST(SampleShapes, TorusCurvaturesAndDirections) {
  const double major = 1.0, minor = 0.35;
  const GroundTruthSample sample = sample_shape(
      Shape::Torus, 2000, {.seed = 5, .torus_major_radius = major, .torus_minor_radius = minor});
  const auto implicit = [&](const Vector3& p) {
    return std::pow(std::hypot(p.x(), p.y()) - major, 2) + p.z() * p.z() - minor * minor;
  };
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = row(sample.positions, i);
    ASSERT_NEAR(implicit(p), 0.0, 1e-12);
    expect_normal_is_gradient(implicit, p, row(sample.normals, i));
    if (i % 20 != 0) continue;
    const Parametrisation x = [&](double a, double b) {
      return Vector3((major + minor * std::cos(b)) * std::cos(a), (major + minor * std::cos(b)) * std::sin(a),
                     minor * std::sin(b));
    };
    expect_curvatures_match(sample, i, x, std::atan2(p.y(), p.x()),
                            std::atan2(p.z(), std::hypot(p.x(), p.y()) - major));
  }
}

TEST(SampleShapes, TorusIsUniformByArea) {
  // The area element ∝ R + r cos b, so the inner half (cos b < 0) holds (π R − 2 r)/(2 π R).
  const double major = 1.0, minor = 0.5;
  const GroundTruthSample sample = sample_shape(
      Shape::Torus, 40000, {.seed = 8, .torus_major_radius = major, .torus_minor_radius = minor});
  int inner = 0;
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i)
    inner += std::hypot(sample.positions(i, 0), sample.positions(i, 1)) < major ? 1 : 0;
  const double expected = (kPi * major - 2 * minor) / (2 * kPi * major);
  EXPECT_NEAR(inner / 40000.0, expected, 4 * std::sqrt(expected * (1 - expected) / 40000));
}

TEST(SampleShapes, GraphSurfacesMatchFundamentalForms) {
  struct Case {
    Shape shape;
    std::function<double(double, double)> f;
    double lo, hi;
  };
  const Case cases[] = {
      {Shape::SinCosSurface, [](double x, double y) { return std::sin(3 * x) + std::cos(y); }, 0.0, 1.0},
      {Shape::ExpSurface, [](double x, double y) { return std::exp(-x * x) + std::exp(-y * y); }, -0.5, 0.5}};
  for (const Case& c : cases) {
    SCOPED_TRACE(shape_names()[static_cast<std::size_t>(c.shape)]);
    const GroundTruthSample sample = sample_shape(c.shape, 1000, {.seed = 11});
    const auto implicit = [&](const Vector3& p) { return p.z() - c.f(p.x(), p.y()); };
    const Parametrisation x = [&](double a, double b) { return Vector3(a, b, c.f(a, b)); };
    for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
      const Vector3 p = row(sample.positions, i);
      ASSERT_NEAR(implicit(p), 0.0, 1e-12);
      ASSERT_TRUE(p.x() >= c.lo && p.x() <= c.hi && p.y() >= c.lo && p.y() <= c.hi);
      expect_normal_is_gradient(implicit, p, row(sample.normals, i));
      const double border = std::min({p.x() - c.lo, c.hi - p.x(), p.y() - c.lo, c.hi - p.y()});
      EXPECT_NEAR(sample.boundary_distances(i), border, 1e-15);
      if (i % 10 == 0) expect_curvatures_match(sample, i, x, p.x(), p.y());
    }
  }
}

TEST(SampleShapes, CylinderPlanesGeometry) {
  const double rho = 0.1, length = 0.5, half_height = 0.5;
  const GroundTruthSample sample = sample_shape(Shape::CylinderPlanes, 4000, {.seed = 2});
  int on_cylinder = 0;
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = row(sample.positions, i), n = row(sample.normals, i);
    ASSERT_LE(std::abs(p.z()), half_height);
    ASSERT_LE(p.x(), length + 1e-15);
    if (p.x() < 0.0) {  // the half-cylinder x² + y² = ρ², κ1 = 1/ρ = 10 along the circle
      ++on_cylinder;
      const auto implicit = [&](const Vector3& q) { return q.x() * q.x() + q.y() * q.y() - rho * rho; };
      ASSERT_NEAR(implicit(p), 0.0, 1e-12);
      expect_normal_is_gradient(implicit, p, n);
      EXPECT_NEAR(sample.curvatures(i, 0), 10.0, 1e-12);
      if (p.x() < -1e-3) {
        const Parametrisation x = [&](double phi, double z) {
          return Vector3(-rho * std::sin(phi), rho * std::cos(phi), z);
        };
        expect_curvatures_match(sample, i, x, std::atan2(-p.x(), p.y()), p.z());
      }
    } else {  // the planes y = ±ρ, normals away from the slab, flat
      ASSERT_NEAR(std::abs(p.y()) - rho, 0.0, 1e-12);
      EXPECT_EQ(n, Vector3(0.0, p.y() > 0 ? 1.0 : -1.0, 0.0));
      EXPECT_EQ(sample.curvatures(i, 0), 0.0);
      EXPECT_TRUE(row(sample.first_directions, i).array().isNaN().all());
    }
  }
  // Uniform by area: the half cylinder has π ρ of the profile's 2 L + π ρ.
  const double expected = kPi * rho / (2 * length + kPi * rho);
  EXPECT_NEAR(on_cylinder / 4000.0, expected, 4 * std::sqrt(expected * (1 - expected) / 4000));
  EXPECT_TRUE(std::isinf(sample.feature_distances(0)));  // smooth: no sharp edge
}

TEST(SampleShapes, IcosahedronFacesNormalsAndFeatureDistances) {
  // Face normals: the 20 vertices of the dual dodecahedron, (±1, ±1, ±1) and cyclic
  // permutations of (0, ±φ, ±1/φ), normalised; the inradius follows from circumradius 1.
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vector3> normals;
  for (const double a : {-1.0, 1.0})
    for (const double b : {-1.0, 1.0}) {
      for (const double c : {-1.0, 1.0}) normals.push_back(Vector3(a, b, c).normalized());
      normals.push_back(Vector3(0, b * phi, a / phi).normalized());
      normals.push_back(Vector3(a / phi, 0, b * phi).normalized());
      normals.push_back(Vector3(b * phi, a / phi, 0).normalized());
    }
  const double edge = 4 / std::sqrt(10 + 2 * std::sqrt(5.0));
  const double inradius = edge * phi * phi / (2 * std::sqrt(3.0));
  // Edges: vertex pairs at distance `edge`, vertices listed one by one.
  std::vector<Vector3> vertices = {{0, -1, -phi}, {0, -1, phi}, {0, 1, -phi}, {0, 1, phi},
                                   {-1, -phi, 0}, {-1, phi, 0}, {1, -phi, 0}, {1, phi, 0},
                                   {-phi, 0, -1}, {-phi, 0, 1}, {phi, 0, -1}, {phi, 0, 1}};
  for (Vector3& vertex : vertices) vertex.normalize();

  const GroundTruthSample sample = sample_shape(Shape::Icosahedron, 3000, {.noise = 0.05, .seed = 4});
  EXPECT_EQ(sample.sharp_edges.size(), 30u);
  EXPECT_EQ(sample.surface_points, sample_icosahedron(3000, 4));  // reuses sample_icosahedron
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = row(sample.surface_points, i), n = row(sample.normals, i);
    double support = -1;
    Vector3 face;
    for (const Vector3& candidate : normals)
      if (candidate.dot(p) > support) {
        support = candidate.dot(p);
        face = candidate;
      }
    ASSERT_NEAR(support, inradius, 1e-12);
    EXPECT_LT((n - face).norm(), 1e-12);
    EXPECT_LE((row(sample.positions, i) - p).norm(), 0.05);
    // Brute force over the 30 edges, from the noisy position.
    const Vector3 q = row(sample.positions, i);
    double best = 1e9;
    for (std::size_t a = 0; a < vertices.size(); ++a)
      for (std::size_t b = a + 1; b < vertices.size(); ++b) {
        if (std::abs((vertices[a] - vertices[b]).norm() - edge) > 1e-9) continue;
        const Vector3 along = vertices[b] - vertices[a];
        const double t = std::clamp((q - vertices[a]).dot(along) / along.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (q - vertices[a] - t * along).norm());
      }
    EXPECT_NEAR(sample.feature_distances(i), best, 1e-12);
    EXPECT_NEAR(row(sample.feature_directions, i).norm(), 1.0, 1e-12);
    EXPECT_EQ(sample.curvatures(i, 0), 0.0);
  }
}

TEST(SampleShapes, CubeLiesOnSurface) {
  const GroundTruthSample sample = sample_shape(Shape::Cube, 3000, {.seed = 6});
  EXPECT_EQ(sample.sharp_edges.size(), 12u);
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = row(sample.positions, i), n = row(sample.normals, i);
    Eigen::Index axis;
    ASSERT_EQ(p.cwiseAbs().maxCoeff(&axis), 1.0);
    EXPECT_EQ(n, Vector3::Unit(axis) * p[axis]);
    // Distance to the nearest edge of [−1, 1]³ from a face point: to the nearest of its 4 sides.
    const Vector3 other = p.cwiseAbs();
    double best = 1e9;
    for (int k = 0; k < 3; ++k)
      if (k != axis) best = std::min(best, 1.0 - other[k]);
    EXPECT_NEAR(sample.feature_distances(i), best, 1e-12);
  }
}

TEST(SampleShapes, FoldedRectangleFeatureDistanceIsExact) {
  for (const double angle : {2.0, 10.0, 30.0, 120.0}) {
    SCOPED_TRACE(angle);
    const double beta = angle * kPi / 360;
    const double noise = 0.05;
    const GroundTruthSample sample =
        sample_shape(Shape::FoldedRectangle, 3000, {.noise = noise, .seed = 9, .fold_angle_degrees = angle});
    ASSERT_EQ(sample.sharp_edges.size(), 1u);
    for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
      const Vector3 s = row(sample.surface_points, i), n = row(sample.normals, i);
      const double side = s.x() >= 0 ? 1.0 : -1.0;
      // The face through the fold (the y axis) with normal (±sin β, 0, cos β).
      EXPECT_LT((n - Vector3(side * std::sin(beta), 0, std::cos(beta))).norm(), 1e-15);
      ASSERT_NEAR(n.dot(s), 0.0, 1e-12);
      ASSERT_LE(std::abs(s.y()), 1.0);
      const double across = std::hypot(s.x(), s.z());  // distance to the fold within the face
      ASSERT_LE(across, 1.0 + 1e-15);
      EXPECT_NEAR(sample.boundary_distances(i), std::min(1 - across, 1 - std::abs(s.y())), 1e-12);
      // From the noisy point: distance to the segment {0} × [−1, 1] × {0}.
      const Vector3 p = row(sample.positions, i);
      const double beyond = std::max(std::abs(p.y()) - 1.0, 0.0);
      EXPECT_NEAR(sample.feature_distances(i), std::sqrt(p.x() * p.x() + p.z() * p.z() + beyond * beyond), 1e-14);
      EXPECT_EQ(row(sample.feature_directions, i).cwiseAbs(), Vector3(0, 1, 0));
    }
  }
  const GroundTruthSample flat = sample_shape(Shape::FoldedRectangle, 10, {.fold_angle_degrees = 0.0});
  EXPECT_TRUE(flat.sharp_edges.empty());
  EXPECT_TRUE(std::isinf(flat.feature_distances(0)));
}

TEST(SampleShapes, NoiseIsUniformInTheBallAndLeavesTheSurfaceAlone) {
  const double noise = 0.1;
  const GroundTruthSample clean = sample_shape(Shape::Torus, 20000, {.seed = 21});
  const GroundTruthSample noisy = sample_shape(Shape::Torus, 20000, {.noise = noise, .seed = 21});
  EXPECT_EQ(clean.surface_points, noisy.surface_points);
  EXPECT_EQ(clean.positions, clean.surface_points);
  // |offset|³ / σ³ is uniform on [0, 1] for a vector uniform in the ball; its direction has mean 0.
  double cubes = 0;
  Vector3 mean = Vector3::Zero();
  for (Eigen::Index i = 0; i < noisy.positions.rows(); ++i) {
    const Vector3 offset = row(noisy.positions, i) - row(noisy.surface_points, i);
    ASSERT_LE(offset.norm(), noise);
    cubes += std::pow(offset.norm() / noise, 3);
    mean += offset / noise;
  }
  EXPECT_NEAR(cubes / 20000, 0.5, 4 * 0.2887 / std::sqrt(20000.0));
  EXPECT_LT((mean / 20000).norm(), 0.02);
}

TEST(SampleShapes, DiagonalBandIsAppendedInTheBand) {
  const GroundTruthSample sample =
      sample_shape(Shape::SinCosSurface, 500, {.seed = 1, .band_count = 2000, .band_width = 0.05});
  ASSERT_EQ(sample.positions.rows(), 2500);
  for (Eigen::Index i = 0; i < 2500; ++i) {
    EXPECT_EQ(sample.in_band(i), i >= 500 ? 1 : 0);
    if (i >= 500) EXPECT_LE(std::abs(sample.positions(i, 0) - sample.positions(i, 1)), 0.025);
  }
  const GroundTruthSample without = sample_shape(Shape::SinCosSurface, 500, {.seed = 1});
  EXPECT_EQ(without.positions, sample.positions.topRows(500));  // the band does not move the rest
  EXPECT_THROW((void)sample_shape(Shape::Sphere, 10, {.band_count = 10}), std::invalid_argument);
}

TEST(SampleShapes, BadOptionsThrow) {
  EXPECT_THROW((void)sample_shape(Shape::Sphere, 10, {.noise = -1}), std::invalid_argument);
  EXPECT_THROW((void)sample_shape(Shape::Sphere, 10, {.sphere_radius = 0}), std::invalid_argument);
  EXPECT_THROW((void)sample_shape(Shape::Torus, 10, {.torus_minor_radius = 2}), std::invalid_argument);
  EXPECT_THROW((void)sample_shape(Shape::FoldedRectangle, 10, {.fold_angle_degrees = 180}), std::invalid_argument);
  EXPECT_EQ(sample_shape(Shape::Cube, 0).positions.rows(), 0);
}

TEST(NearestSegments, MatchesBruteForce) {
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<LineSegment> segments;
  for (int s = 0; s < 60; ++s) {  // lengths from 0.001 to ~3, so pieces differ a lot
    const Vector3 start(unit(generator), unit(generator), unit(generator));
    const double length = std::pow(10.0, 1.5 * unit(generator) - 1.0);
    segments.push_back({start, start + length * Vector3(unit(generator), unit(generator), unit(generator)).normalized()});
  }
  Points points(3000, 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) << 2 * unit(generator), 2 * unit(generator), 2 * unit(generator);
  Eigen::VectorXd distances;
  Points directions;
  nearest_segments(points, segments, distances, directions);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double best = 1e9;
    for (const LineSegment& segment : segments) {
      const Vector3 along = segment.end - segment.start;
      const double t = std::clamp((row(points, i) - segment.start).dot(along) / along.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (row(points, i) - segment.start - t * along).norm());
    }
    ASSERT_NEAR(distances(i), best, 1e-14) << i;
  }
  nearest_segments(points, {}, distances, directions);
  EXPECT_TRUE(std::isinf(distances(0)));
  EXPECT_TRUE(std::isnan(directions(0, 0)));
}

TEST(SampleSharpEdges, MidpointsOfEqualPieces) {
  const FeatureSampling features = sample_sharp_edges({{{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0.5, 0}}}, 0.3);
  ASSERT_EQ(features.positions.rows(), 4 + 2);  // ⌈1/0.3⌉ = 4, the empty one skipped, ⌈0.5/0.3⌉ = 2
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(features.positions(k, 0), (k + 0.5) / 4, 1e-15);
    EXPECT_EQ(row(features.directions, k), Vector3(1, 0, 0));
  }
  EXPECT_NEAR(features.positions(5, 1), 0.375, 1e-15);
  EXPECT_THROW((void)sample_sharp_edges({}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
