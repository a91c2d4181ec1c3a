// src/segment/mesh_patches.cpp — smooth patches of a mesh (dihedral angle) and their transfer to
// sampled points (nearest triangle), the ground truth of the fandisk experiment (Fig. 16).
#include "vcm/segment/mesh_patches.h"

#include "common/parallel.h"
#include "vcm/sample/sample_shapes.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace vcm {
namespace {

// Vertex ids after merging bit-identical positions (as mesh_edges does).
std::vector<int> merged_vertices(const TriangleMesh& mesh) {
  std::map<std::tuple<double, double, double>, int> ids;
  std::vector<int> merged(static_cast<std::size_t>(mesh.vertices.rows()));
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    merged[v] = ids.emplace(std::make_tuple(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2)), static_cast<int>(v))
                    .first->second;
  return merged;
}

// The undirected edges of the mesh (merged vertex ids) and, for each, its triangles and whether
// each traverses it from the smaller id to the larger.
std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edge_triangles(const TriangleMesh& mesh, const std::vector<int>& merged) {
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int corner = 0; corner < 3; ++corner) {
      const int a = merged[mesh.triangles(t, corner)], b = merged[mesh.triangles(t, (corner + 1) % 3)];
      if (a == b) continue;
      edges[{std::min(a, b), std::max(a, b)}].emplace_back(static_cast<int>(t), a < b);
    }
  return edges;
}

Eigen::Vector3d triangle_normal(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                        c = mesh.vertices.row(mesh.triangles(t, 2));
  return (b - a).cross(c - a);
}

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Squared distance from p to the triangle abc (closest point by regions, Ericson,
// "Real-Time Collision Detection" §5.1.5).
double squared_distance_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double denominator = va + vb + vc;
  if (!(denominator > 0)) return std::min({ap.squaredNorm(), bp.squaredNorm(), cp.squaredNorm()});  // degenerate
  const double v = vb / denominator, w = vc / denominator;
  return (p - (a + ab * v + ac * w)).squaredNorm();
}

}  // namespace

Eigen::VectorXi mesh_patches(const TriangleMesh& mesh, double feature_angle_degrees) {
  if (!(feature_angle_degrees >= 0.0 && feature_angle_degrees < 180.0))
    throw std::invalid_argument("feature_angle_degrees must be in [0, 180), got " + std::to_string(feature_angle_degrees));
  const std::vector<int> merged = merged_vertices(mesh);
  const int count = static_cast<int>(mesh.triangles.rows());
  std::vector<int> parent(static_cast<std::size_t>(count));
  std::iota(parent.begin(), parent.end(), 0);
  const double limit = feature_angle_degrees * std::numbers::pi / 180.0;
  for (const auto& [edge, triangles] : edge_triangles(mesh, merged)) {
    if (triangles.size() != 2) continue;  // open border or non-manifold: joins nothing
    const auto [s, s_forward] = triangles[0];
    const auto [t, t_forward] = triangles[1];
    Eigen::Vector3d ns = triangle_normal(mesh, s), nt = triangle_normal(mesh, t);
    if (ns.norm() == 0.0 || nt.norm() == 0.0) continue;
    if (s_forward == t_forward) nt = -nt;  // inconsistent orientation
    const double angle = std::atan2(ns.cross(nt).norm(), ns.dot(nt));
    if (angle <= limit) parent[find(parent, s)] = find(parent, t);
  }
  Eigen::VectorXi labels(count);
  std::vector<int> label_of_root(static_cast<std::size_t>(count), -1);
  int next = 0;
  for (int t = 0; t < count; ++t) {
    const int root = find(parent, t);
    if (label_of_root[root] < 0) label_of_root[root] = next++;
    labels[t] = label_of_root[root];
  }
  return labels;
}

PointPatches point_patches(const TriangleMesh& mesh, const Eigen::VectorXi& triangle_patches, const Points& points) {
  const Eigen::Index count = mesh.triangles.rows();
  if (triangle_patches.size() != count)
    throw std::invalid_argument("triangle_patches: " + std::to_string(triangle_patches.size()) + " labels for " +
                                std::to_string(count) + " triangles");
  // Borders: edges whose triangles are not all of one patch, and edges of one triangle.
  const std::vector<int> merged = merged_vertices(mesh);
  std::vector<LineSegment> borders;
  for (const auto& [edge, triangles] : edge_triangles(mesh, merged)) {
    bool border = triangles.size() == 1;
    for (const auto& [t, forward] : triangles) border |= triangle_patches[t] != triangle_patches[triangles[0].first];
    if (border) borders.push_back({mesh.vertices.row(edge.first).transpose(), mesh.vertices.row(edge.second).transpose()});
  }
  // Nearest triangle: the nearest of 16 centroids gives an upper bound d; every triangle within d
  // has its centroid within d + (its largest centroid–vertex distance).
  Points centroids(count, 3);
  double largest_radius = 0.0;
  for (Eigen::Index t = 0; t < count; ++t) {
    centroids.row(t) = (mesh.vertices.row(mesh.triangles(t, 0)) + mesh.vertices.row(mesh.triangles(t, 1)) +
                        mesh.vertices.row(mesh.triangles(t, 2))) / 3.0;
    for (int corner = 0; corner < 3; ++corner)
      largest_radius = std::max(largest_radius, (mesh.vertices.row(mesh.triangles(t, corner)) - centroids.row(t)).norm());
  }
  const KdTree tree(centroids);
  PointPatches result;
  result.patches.resize(points.rows());
  result.triangles.resize(points.rows());
  detail::for_each_index(static_cast<std::size_t>(points.rows()), 0, nullptr, [&](std::size_t i) {
    const Eigen::Vector3d p = points.row(static_cast<Eigen::Index>(i)).transpose();
    const auto distance_to = [&](Eigen::Index t) {
      return squared_distance_to_triangle(p, mesh.vertices.row(mesh.triangles(t, 0)).transpose(),
                                          mesh.vertices.row(mesh.triangles(t, 1)).transpose(),
                                          mesh.vertices.row(mesh.triangles(t, 2)).transpose());
    };
    thread_local std::vector<Neighbor> found;
    tree.nearest(p, 16, found);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index nearest = -1;
    const auto consider = [&](Eigen::Index t) {
      const double d = distance_to(t);
      if (d < best || (d == best && t < nearest)) best = d, nearest = t;
    };
    for (const Neighbor& n : found) consider(n.index);
    tree.within_radius(p, std::sqrt(best) + largest_radius, found);
    for (const Neighbor& n : found) consider(n.index);
    result.triangles[static_cast<Eigen::Index>(i)] = static_cast<int>(nearest);
    result.patches[static_cast<Eigen::Index>(i)] = triangle_patches[nearest];
  });
  Points directions;
  nearest_segments(points, borders, result.border_distances, directions);
  return result;
}

}  // namespace vcm
