// src/voronoi/voronoi_cell.cpp — clip-and-certify construction of one Voronoi cell.
#include "vcm/voronoi/voronoi_cell.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vcm {
namespace {

// A vertex is violated when a sample is closer to it than p by more than this relative margin;
// smaller violations would cut slivers of relative size 1e-10, far below the 1e-6 accuracy goal,
// and ignoring them makes ties (co-spherical samples) terminate.
constexpr double kRelativeViolation = 1e-10;

// Points are "on" a clipping plane within this fraction of R.
constexpr double kRelativeTolerance = 1e-12;

bool is_certified(const std::vector<Eigen::Vector3d>& certified, const Eigen::Vector3d& vertex,
                  double tolerance) {
  for (const Eigen::Vector3d& done : certified) {
    if ((done - vertex).cwiseAbs().maxCoeff() <= tolerance) return true;
  }
  return false;
}

}  // namespace

VoronoiCellReport voronoi_cell(const Points& points, const KdTree& tree, Eigen::Index site, double offset_radius,
                               ConvexCell& cell, const VoronoiCellOptions& options) {
  const Eigen::Vector3d p = points.row(site).transpose();
  const double tolerance = kRelativeTolerance * offset_radius;
  // A bisector at distance |q|/2 ≥ √3·R misses the cube entirely.
  const double squared_reach = 12.0 * offset_radius * offset_radius;

  VoronoiCellReport report;
  cell.reset_to_cube(offset_radius);

  const auto clip_by = [&](const Eigen::Vector3d& q_centred) {
    // Bisector half-space {x : |x| ≤ |x − q|}  ⇔  q·x ≤ |q|²/2.
    if (cell.clip(q_centred, 0.5 * q_centred.squaredNorm(), tolerance)) ++report.clip_count;
    if (report.clip_count > options.max_clips)
      throw std::logic_error("voronoi_cell: clip bound exceeded (degenerate input?)");
  };

  thread_local std::vector<Neighbor> neighbors;
  tree.nearest(p, options.initial_neighbor_count, neighbors);
  bool saw_duplicate = false;
  for (const Neighbor& neighbor : neighbors) {
    if (neighbor.index == site) continue;
    const Eigen::Vector3d q = points.row(neighbor.index).transpose() - p;
    if (q.isZero(0.0)) {
      saw_duplicate = true;
      continue;
    }
    if (q.squaredNorm() < squared_reach) clip_by(q);
  }
  if (saw_duplicate) {
    // Count every bit-identical copy, not only those among the first neighbours.
    thread_local std::vector<Neighbor> copies;
    tree.within_radius(p, std::sqrt(std::numeric_limits<double>::denorm_min()), copies);
    for (const Neighbor& copy : copies) {
      if (copy.index != site && (points.row(copy.index).transpose() - p).isZero(0.0))
        ++report.duplicate_count;
    }
  }

  // Certification (docs/method.md, "The Voronoi cell, exact for any R"): every vertex must have p among its nearest samples.
  thread_local std::vector<Eigen::Vector3d> vertices;
  thread_local std::vector<Eigen::Vector3d> certified;
  certified.clear();
  bool changed = true;
  while (changed) {
    changed = false;
    cell.collect_vertices(vertices, tolerance);
    for (const Eigen::Vector3d& vertex : vertices) {
      if (is_certified(certified, vertex, tolerance)) continue;
      ++report.certificate_queries;
      const Neighbor closest = tree.nearest(p + vertex);
      const Eigen::Vector3d q = points.row(closest.index).transpose() - p;
      const double squared_to_q = (vertex - q).squaredNorm();
      const double squared_to_p = vertex.squaredNorm();
      if (squared_to_q < squared_to_p * (1.0 - kRelativeViolation) && !q.isZero(0.0)) {
        const int clips_before = report.clip_count;
        clip_by(q);
        if (report.clip_count != clips_before) {
          changed = true;
          break;  // the vertex set changed: collect it again
        }
      }
      certified.push_back(vertex);
    }
  }
  return report;
}

}  // namespace vcm
