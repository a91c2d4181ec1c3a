// src/sample/sample_mesh.cpp — area-uniform samples of a triangle mesh, and its sharp edges
// (dihedral angle above a threshold) and open border.
#include "vcm/sample/sample_mesh.h"

#include "sample/sample_support.h"
#include "vcm/errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

using detail::SurfacePoint;

void check_feature_angle(double degrees) {
  if (!(degrees >= 0.0 && degrees < 180.0))
    throw std::invalid_argument("feature_angle_degrees must be in [0, 180), got " +
                                std::to_string(degrees));
}

/// Per vertex: the smallest index of a vertex at the bit-identical position (welds STL soups).
std::vector<int> weld_vertices(const TriangleMesh& mesh) {
  std::vector<int> order(static_cast<std::size_t>(mesh.vertices.rows()));
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    for (int axis = 0; axis < 3; ++axis)
      if (mesh.vertices(a, axis) != mesh.vertices(b, axis))
        return mesh.vertices(a, axis) < mesh.vertices(b, axis);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> canonical(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const bool same = k > 0 && (mesh.vertices.row(order[k]).array() ==
                                mesh.vertices.row(order[k - 1]).array()).all();
    canonical[static_cast<std::size_t>(order[k])] =
        same ? canonical[static_cast<std::size_t>(order[k - 1])] : order[k];
  }
  return canonical;
}

Eigen::Vector3d corner(const TriangleMesh& mesh, int triangle, int k) {
  return mesh.vertices.row(mesh.triangles(triangle, k)).transpose();
}

/// (b − a) × (c − a): twice the area times the unit normal (right-hand rule).
Eigen::Vector3d area_vector(const TriangleMesh& mesh, int triangle) {
  const Eigen::Vector3d a = corner(mesh, triangle, 0);
  return (corner(mesh, triangle, 1) - a).cross(corner(mesh, triangle, 2) - a);
}

}  // namespace

MeshEdges mesh_edges(const TriangleMesh& mesh, double feature_angle_degrees) {
  check_feature_angle(feature_angle_degrees);
  const std::vector<int> canonical = weld_vertices(mesh);
  struct HalfEdge {
    int low, high;   // canonical vertex ids, low < high
    int triangle;
    bool forward;    // the triangle runs low → high
  };
  std::vector<HalfEdge> half_edges;
  for (int t = 0; t < static_cast<int>(mesh.triangles.rows()); ++t) {
    if (!(area_vector(mesh, t).norm() > 0.0)) continue;  // degenerate: no normal
    for (int k = 0; k < 3; ++k) {
      const int a = canonical[static_cast<std::size_t>(mesh.triangles(t, k))];
      const int b = canonical[static_cast<std::size_t>(mesh.triangles(t, (k + 1) % 3))];
      if (a != b) half_edges.push_back({std::min(a, b), std::max(a, b), t, a < b});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.low != y.low ? x.low < y.low : x.high < y.high;
  });
  const double threshold = feature_angle_degrees * detail::kPi / 180.0;
  MeshEdges edges;
  for (std::size_t first = 0; first < half_edges.size();) {
    std::size_t last = first + 1;
    while (last < half_edges.size() && half_edges[last].low == half_edges[first].low &&
           half_edges[last].high == half_edges[first].high)
      ++last;
    const LineSegment segment{mesh.vertices.row(half_edges[first].low).transpose(),
                              mesh.vertices.row(half_edges[first].high).transpose()};
    if (last - first == 1) {
      edges.boundary.push_back(segment);
    } else if (last - first > 2) {
      edges.sharp.push_back(segment);  // non-manifold
    } else {
      const Eigen::Vector3d n0 = area_vector(mesh, half_edges[first].triangle).normalized();
      Eigen::Vector3d n1 = area_vector(mesh, half_edges[first + 1].triangle).normalized();
      if (half_edges[first].forward == half_edges[first + 1].forward) n1 = -n1;  // inconsistent
      const double angle = std::atan2(n0.cross(n1).norm(), n0.dot(n1));
      if (angle > threshold) edges.sharp.push_back(segment);
    }
    first = last;
  }
  return edges;
}

GroundTruthSample sample_mesh(const TriangleMesh& mesh, std::size_t count, const SampleOptions& options) {
  detail::check_noise(options.noise);
  check_feature_angle(options.feature_angle_degrees);
  if (options.band_count > 0)
    throw std::invalid_argument("band_count: a mesh has no parameter square for the diagonal band");
  const auto triangle_count = static_cast<std::size_t>(mesh.triangles.rows());
  std::vector<double> cumulative(triangle_count);
  double total = 0.0;
  for (std::size_t t = 0; t < triangle_count; ++t) {
    total += 0.5 * area_vector(mesh, static_cast<int>(t)).norm();
    cumulative[t] = total;
  }
  if (!(total > 0.0) || !std::isfinite(total))
    throw InputError("mesh has no triangle of positive area");

  std::mt19937_64 generator = detail::random_stream(options.seed, 0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SurfacePoint> surface(count);
  for (SurfacePoint& point : surface) {
    // A triangle with probability area / total: the first whose cumulative area exceeds U·total
    // (zero-area triangles can never be that first one).
    const double target = unit(generator) * total;
    auto t = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                                      cumulative.begin());
    while (t >= triangle_count || (t > 0 && cumulative[t] == cumulative[t - 1])) --t;  // rounding
    double u = unit(generator), v = unit(generator);
    if (u + v > 1.0) {  // fold the upper half of the unit square onto the lower one
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const int triangle = static_cast<int>(t);
    const Eigen::Vector3d a = corner(mesh, triangle, 0);
    point.position = a + u * (corner(mesh, triangle, 1) - a) + v * (corner(mesh, triangle, 2) - a);
    point.normal = area_vector(mesh, triangle).normalized();
    point.k1 = point.k2 = detail::kNaN;  // see sample_mesh.h: no curvature truth for a mesh
  }
  MeshEdges edges = mesh_edges(mesh, options.feature_angle_degrees);
  GroundTruthSample sample = detail::make_ground_truth(surface, count, std::move(edges.sharp), options);
  Points unused_directions;
  nearest_segments(sample.surface_points, edges.boundary, sample.boundary_distances, unused_directions);
  return sample;
}

}  // namespace vcm
