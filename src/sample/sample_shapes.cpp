// src/sample/sample_shapes.cpp — the closed test shapes (icosahedron, cube, sphere, torus), the
// dispatch to the parameter-square and implicit shapes, the noise models and the §6.2.1 band, and
// the ground truth layout shared with sample_mesh.cpp.
#include "vcm/sample/sample_shapes.h"

#include "sample/sample_support.h"
#include "vcm/sample/implicit_surface.h"
#include "vcm/sample/sample_icosahedron.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

using detail::kPi;
using detail::SurfacePoint;

/// The 12 vertices of sample_icosahedron.h: cyclic permutations of (0, ±1, ±φ) / √(1 + φ²).
std::vector<Eigen::Vector3d> icosahedron_vertices() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double scale = 1.0 / std::sqrt(1.0 + phi * phi);
  std::vector<Eigen::Vector3d> vertices;
  for (const double one : {-1.0, 1.0})
    for (const double golden : {-phi, phi}) {
      vertices.push_back(scale * Eigen::Vector3d(0.0, one, golden));
      vertices.push_back(scale * Eigen::Vector3d(one, golden, 0.0));
      vertices.push_back(scale * Eigen::Vector3d(golden, 0.0, one));
    }
  return vertices;
}

/// The 30 edges (vertex pairs at the shortest distance) and the 20 unit face normals (the face
/// centroids, normalised: the solid is regular and centred at the origin).
void icosahedron_edges_and_normals(std::vector<LineSegment>& edges,
                                   std::vector<Eigen::Vector3d>& normals) {
  const std::vector<Eigen::Vector3d> vertices = icosahedron_vertices();
  const double edge_length = 2.0 / std::sqrt(1.0 + std::pow((1.0 + std::sqrt(5.0)) / 2.0, 2));
  const auto adjacent = [&](std::size_t a, std::size_t b) {
    return std::abs((vertices[a] - vertices[b]).norm() - edge_length) < 1e-9;
  };
  for (std::size_t a = 0; a < vertices.size(); ++a)
    for (std::size_t b = a + 1; b < vertices.size(); ++b) {
      if (!adjacent(a, b)) continue;
      edges.push_back({vertices[a], vertices[b]});
      for (std::size_t c = b + 1; c < vertices.size(); ++c)
        if (adjacent(a, c) && adjacent(b, c))
          normals.push_back((vertices[a] + vertices[b] + vertices[c]).normalized());
    }
  if (edges.size() != 30 || normals.size() != 20)
    throw std::logic_error("sample_shape: icosahedron construction failed");
}

std::vector<SurfacePoint> icosahedron_points(std::size_t count, unsigned seed,
                                             std::vector<LineSegment>& edges) {
  std::vector<Eigen::Vector3d> normals;
  icosahedron_edges_and_normals(edges, normals);
  const Points points = sample_icosahedron(count, seed);
  std::vector<SurfacePoint> surface(count);
  for (std::size_t i = 0; i < count; ++i) {
    SurfacePoint& point = surface[i];
    point.position = points.row(static_cast<Eigen::Index>(i)).transpose();
    // The face holding a point of a convex polytope maximises n·p over the faces.
    double best = -2.0;
    for (const Eigen::Vector3d& normal : normals)
      if (normal.dot(point.position) > best) {
        best = normal.dot(point.position);
        point.normal = normal;
      }
  }
  return surface;  // flat faces: κ = 0, directions NaN
}

std::vector<SurfacePoint> cube_points(std::size_t count, std::mt19937_64& generator,
                                      std::vector<LineSegment>& edges) {
  for (int axis = 0; axis < 3; ++axis)  // the 4 edges parallel to each axis
    for (const double a : {-1.0, 1.0})
      for (const double b : {-1.0, 1.0}) {
        Eigen::Vector3d start, end;
        start[axis] = -1.0;
        end[axis] = 1.0;
        start[(axis + 1) % 3] = end[(axis + 1) % 3] = a;
        start[(axis + 2) % 3] = end[(axis + 2) % 3] = b;
        edges.push_back({start, end});
      }
  std::uniform_int_distribution<int> face(0, 5);  // equal areas: a uniform face
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  std::vector<SurfacePoint> surface(count);
  for (SurfacePoint& point : surface) {
    const int f = face(generator);
    const int axis = f / 2;
    const double side = f % 2 == 0 ? -1.0 : 1.0;
    point.position[axis] = side;
    point.position[(axis + 1) % 3] = coordinate(generator);
    point.position[(axis + 2) % 3] = coordinate(generator);
    point.normal = Eigen::Vector3d::Zero();
    point.normal[axis] = side;
  }
  return surface;
}

std::vector<SurfacePoint> sphere_points(std::size_t count, double radius,
                                        std::mt19937_64& generator) {
  std::normal_distribution<double> gaussian;
  std::vector<SurfacePoint> surface(count);
  for (SurfacePoint& point : surface) {
    do {
      point.normal = {gaussian(generator), gaussian(generator), gaussian(generator)};
    } while (point.normal.squaredNorm() < 1e-20);
    point.normal.normalize();
    point.position = radius * point.normal;
    point.k1 = point.k2 = 1.0 / radius;  // dn = I / ρ; umbilic, so directions stay NaN
  }
  return surface;
}

/// X(a, b) = ((R + r cos b) cos a, (R + r cos b) sin a, r sin b); the area element is
/// r (R + r cos b) da db, so b is drawn by rejection with acceptance (R + r cos b) / (R + r).
std::vector<SurfacePoint> torus_points(std::size_t count, double major, double minor,
                                       std::mt19937_64& generator) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SurfacePoint> surface(count);
  for (SurfacePoint& point : surface) {
    const double a = angle(generator);
    double b = 0.0;
    do {
      b = angle(generator);
    } while (unit(generator) * (major + minor) > major + minor * std::cos(b));
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    point.normal = {cb * ca, cb * sa, sb};  // outward
    point.position = Eigen::Vector3d(major * ca, major * sa, 0.0) + minor * point.normal;
    // Along the tube's circle κ = 1/r; along the parallel κ = cos b / (R + r cos b); the first
    // is the larger in magnitude since r |cos b| <= R + r cos b.
    point.k1 = 1.0 / minor;
    point.d1 = {-sb * ca, -sb * sa, cb};
    point.k2 = cb / (major + minor * cb);
    point.d2 = {-sa, ca, 0.0};
  }
  return surface;
}

void check_options(Shape shape, const SampleOptions& options) {
  detail::check_noise(options.noise);
  const auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(name) + " must be a positive finite number, got " +
                                  std::to_string(value));
  };
  positive(options.sphere_radius, "sphere_radius");
  positive(options.torus_major_radius, "torus_major_radius");
  positive(options.torus_minor_radius, "torus_minor_radius");
  if (!(options.torus_minor_radius < options.torus_major_radius))
    throw std::invalid_argument("torus_minor_radius must be smaller than torus_major_radius");
  if (!(options.fold_angle_degrees >= 0.0 && options.fold_angle_degrees < 180.0))
    throw std::invalid_argument("fold_angle_degrees must be in [0, 180), got " +
                                std::to_string(options.fold_angle_degrees));
  if (!(options.band_width > 0.0 && options.band_width <= 1.0))
    throw std::invalid_argument("band_width must be in (0, 1], got " +
                                std::to_string(options.band_width));
  if (options.band_count > 0 && !detail::has_parameter_square(shape))
    throw std::invalid_argument("band_count: the diagonal band needs a shape with a parameter "
                                "square (folded-rectangle, sincos, exp, cylinder-planes)");
}

}  // namespace

namespace detail {

std::mt19937_64 random_stream(unsigned seed, unsigned stream) {
  std::seed_seq sequence{seed, stream};
  return std::mt19937_64(sequence);
}

Eigen::Vector3d ball_noise(std::mt19937_64& generator, double radius) {
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  Eigen::Vector3d offset;
  do {
    offset = {symmetric(generator), symmetric(generator), symmetric(generator)};
  } while (offset.squaredNorm() > 1.0);
  return radius * offset;
}

Eigen::Vector3d gaussian_noise(std::mt19937_64& generator, double sigma) {
  std::normal_distribution<double> normal(0.0, sigma);
  return {normal(generator), normal(generator), normal(generator)};  // braced: drawn x, y, z in order
}

void check_noise(double noise) {
  if (!(noise >= 0.0) || !std::isfinite(noise))
    throw std::invalid_argument("noise must be a finite number >= 0, got " + std::to_string(noise));
}

void set_principal_frame(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                         const Eigen::Vector3d& x_aa, const Eigen::Vector3d& x_ab,
                         const Eigen::Vector3d& x_bb, SurfacePoint& point) {
  const Eigen::Vector3d& n = point.normal;
  Eigen::Matrix<double, 3, 2> frame;  // T = [t1, n × t1], orthonormal, tangent
  frame.col(0) = x_a.normalized();
  frame.col(1) = n.cross(frame.col(0));
  Eigen::Matrix<double, 3, 2> jacobian;
  jacobian << x_a, x_b;
  const Eigen::Matrix2d inverse = (frame.transpose() * jacobian).inverse();
  Eigen::Matrix2d second;  // B_ij = X_ij · n
  second << x_aa.dot(n), x_ab.dot(n), x_ab.dot(n), x_bb.dot(n);
  Eigen::Matrix2d shape = inverse.transpose() * second * inverse;
  shape = 0.5 * (shape + shape.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(shape);
  // dn = −S, so κ = −λ; order by magnitude.
  int first = std::abs(solver.eigenvalues()(0)) >= std::abs(solver.eigenvalues()(1)) ? 0 : 1;
  point.k1 = -solver.eigenvalues()(first);
  point.k2 = -solver.eigenvalues()(1 - first);
  if (std::abs(std::abs(point.k1) - std::abs(point.k2)) <= 1e-12 * (1.0 + std::abs(point.k1))) {
    point.d1 = point.d2 = Eigen::Vector3d::Constant(kNaN);
  } else {
    point.d1 = (frame * solver.eigenvectors().col(first)).normalized();
    point.d2 = (frame * solver.eigenvectors().col(1 - first)).normalized();
  }
}

GroundTruthSample make_ground_truth(const std::vector<SurfacePoint>& surface,
                                    std::size_t regular_count, std::vector<LineSegment> sharp_edges,
                                    const SampleOptions& options) {
  const auto rows = static_cast<Eigen::Index>(surface.size());
  GroundTruthSample sample;
  sample.surface_points.resize(rows, 3);
  sample.positions.resize(rows, 3);
  sample.normals.resize(rows, 3);
  sample.curvatures.resize(rows, 2);
  sample.first_directions.resize(rows, 3);
  sample.second_directions.resize(rows, 3);
  sample.boundary_distances.resize(rows);
  sample.in_band.resize(rows);
  std::mt19937_64 noise = random_stream(options.seed, 1);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const SurfacePoint& point = surface[static_cast<std::size_t>(i)];
    sample.surface_points.row(i) = point.position.transpose();
    Eigen::Vector3d position = point.position;
    if (options.noise > 0.0)
      position += options.noise_model == NoiseModel::Gaussian ? gaussian_noise(noise, options.noise)
                                                              : ball_noise(noise, options.noise);  // §7.3.1
    sample.positions.row(i) = position.transpose();
    sample.normals.row(i) = point.normal.transpose();
    sample.curvatures.row(i) << point.k1, point.k2;
    sample.first_directions.row(i) = point.d1.transpose();
    sample.second_directions.row(i) = point.d2.transpose();
    sample.boundary_distances(i) = point.boundary_distance;
    sample.in_band(i) = static_cast<std::size_t>(i) >= regular_count ? 1 : 0;
  }
  nearest_segments(sample.positions, sharp_edges, sample.feature_distances,
                   sample.feature_directions);
  sample.sharp_edges = std::move(sharp_edges);
  return sample;
}

}  // namespace detail

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> names = {
      "icosahedron", "cube", "sphere", "torus", "folded-rectangle", "sincos", "exp", "cylinder-planes",
      "ellipsoid", "tanglecube", "implicit-torus", "open-cylinder", "saddle", "paraboloid",
      "cassini"};
  return names;
}

std::optional<Shape> shape_from_name(const std::string& name) {
  const std::vector<std::string>& names = shape_names();
  const auto found = std::find(names.begin(), names.end(), name);
  if (found == names.end()) return std::nullopt;
  return static_cast<Shape>(found - names.begin());
}

GroundTruthSample sample_shape(Shape shape, std::size_t count, const SampleOptions& options) {
  check_options(shape, options);
  std::mt19937_64 generator = detail::random_stream(options.seed, 0);
  std::vector<LineSegment> edges;
  std::vector<SurfacePoint> surface;
  if (is_implicit_shape(shape)) {
    Eigen::Vector3d centre;
    double scale = 1.0;
    surface = detail::implicit_shape_points(shape, count, options.seed, centre, scale);
    GroundTruthSample sample = detail::make_ground_truth(surface, count, {}, options);
    sample.normalisation_centre = centre;
    sample.normalisation_scale = scale;
    return sample;
  }
  switch (shape) {
    case Shape::Icosahedron:
      surface = icosahedron_points(count, options.seed, edges);
      break;
    case Shape::Cube:
      surface = cube_points(count, generator, edges);
      break;
    case Shape::Sphere:
      surface = sphere_points(count, options.sphere_radius, generator);
      break;
    case Shape::Torus:
      surface = torus_points(count, options.torus_major_radius, options.torus_minor_radius, generator);
      break;
    default: {
      edges = detail::parameter_square_sharp_edges(shape, options);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      surface.reserve(count + options.band_count);
      for (std::size_t i = 0; i < count; ++i) {
        const double u = unit(generator);
        surface.push_back(detail::parameter_square_point(shape, u, unit(generator), options));
      }
      // §6.2.1: extra points uniform in the band |u − v| <= w/2 (rejection from the square).
      std::mt19937_64 band = detail::random_stream(options.seed, 2);
      for (std::size_t i = 0; i < options.band_count; ++i) {
        double u = 0.0, v = 0.0;
        do {
          u = unit(band);
          v = unit(band);
        } while (std::abs(u - v) > 0.5 * options.band_width);
        surface.push_back(detail::parameter_square_point(shape, u, v, options));
      }
    }
  }
  return detail::make_ground_truth(surface, count, std::move(edges), options);
}

FeatureSampling sample_sharp_edges(const std::vector<LineSegment>& segments, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("spacing must be a positive finite number, got " +
                                std::to_string(spacing));
  double total = 0.0;
  for (const LineSegment& segment : segments)
    total += std::ceil((segment.end - segment.start).norm() / spacing);
  if (total > 5e7)
    throw std::invalid_argument("spacing " + std::to_string(spacing) + " gives " +
                                std::to_string(total) + " feature points (at most 5e7)");
  FeatureSampling features;
  features.positions.resize(static_cast<Eigen::Index>(total), 3);
  features.directions.resize(static_cast<Eigen::Index>(total), 3);
  Eigen::Index row = 0;
  for (const LineSegment& segment : segments) {
    const Eigen::Vector3d along = segment.end - segment.start;
    const double length = along.norm();
    if (!(length > 0.0)) continue;
    const auto pieces = static_cast<Eigen::Index>(std::ceil(length / spacing));
    for (Eigen::Index k = 0; k < pieces; ++k, ++row) {
      const double t = (static_cast<double>(k) + 0.5) / static_cast<double>(pieces);
      features.positions.row(row) = (segment.start + t * along).transpose();
      features.directions.row(row) = (along / length).transpose();
    }
  }
  features.positions.conservativeResize(row, 3);
  features.directions.conservativeResize(row, 3);
  return features;
}

}  // namespace vcm
