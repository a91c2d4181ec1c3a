// src/sample/nearest_segments.cpp — exact distance from many points to a set of line segments.
//
// The segments are cut into pieces no longer than h and a kd-tree is built on the pieces'
// midpoints. For a query p: the piece P0 of the nearest midpoint gives an upper bound d0 =
// dist(p, P0) on the answer; a piece P with midpoint m has dist(p, P) >= |p − m| − h/2, so every
// piece that can beat d0 has its midpoint within d0 + h/2 of p, and a radius query finds them all.
#include "vcm/sample/sample_shapes.h"

#include "common/parallel.h"
#include "vcm/spatial/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vcm {
namespace {

double point_segment_distance(const Eigen::Vector3d& point, const Eigen::Vector3d& start,
                              const Eigen::Vector3d& end) {
  const Eigen::Vector3d along = end - start;
  const double t = std::clamp((point - start).dot(along) / along.squaredNorm(), 0.0, 1.0);
  return (point - (start + t * along)).norm();
}

}  // namespace

void nearest_segments(const Points& points, const std::vector<LineSegment>& segments,
                      Eigen::VectorXd& distances, Points& directions) {
  distances.setConstant(points.rows(), std::numeric_limits<double>::infinity());
  directions.setConstant(points.rows(), 3, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> lengths;
  double total_length = 0.0;
  for (const LineSegment& segment : segments) {
    const double length = (segment.end - segment.start).norm();
    if (length > 0.0 && std::isfinite(length)) {
      lengths.push_back(length);
      total_length += length;
    }
  }
  if (lengths.empty() || points.rows() == 0) return;

  // Piece length: a quarter of the median segment, and at most ~4 million pieces in all.
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  const double piece_length = std::max(0.25 * lengths[lengths.size() / 2], total_length / 4e6);
  std::vector<Eigen::Vector3d> starts, ends;
  std::vector<std::size_t> parents;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Eigen::Vector3d along = segments[s].end - segments[s].start;
    const double length = along.norm();
    if (!(length > 0.0) || !std::isfinite(length)) continue;
    const auto pieces = static_cast<std::size_t>(std::ceil(length / piece_length));
    for (std::size_t k = 0; k < pieces; ++k) {
      starts.push_back(segments[s].start + (static_cast<double>(k) / pieces) * along);
      ends.push_back(k + 1 == pieces ? segments[s].end
                                     : segments[s].start + (static_cast<double>(k + 1) / pieces) * along);
      parents.push_back(s);
    }
  }
  Points midpoints(static_cast<Eigen::Index>(starts.size()), 3);
  double half_length = 0.0;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    midpoints.row(static_cast<Eigen::Index>(k)) = (0.5 * (starts[k] + ends[k])).transpose();
    half_length = std::max(half_length, 0.5 * (ends[k] - starts[k]).norm());
  }
  const KdTree tree(midpoints);

  detail::for_each_index(static_cast<std::size_t>(points.rows()), 0, nullptr, [&](std::size_t i) {
    thread_local std::vector<Neighbor> candidates;
    const Eigen::Vector3d p = points.row(static_cast<Eigen::Index>(i)).transpose();
    const auto nearest = static_cast<std::size_t>(tree.nearest(p).index);
    double best = point_segment_distance(p, starts[nearest], ends[nearest]);
    std::size_t best_piece = nearest;
    // Slightly enlarged so that rounding in the bound cannot drop the true nearest piece.
    tree.within_radius(p, (best + half_length) * (1.0 + 1e-12) + 1e-300, candidates);
    for (const Neighbor& candidate : candidates) {
      const auto k = static_cast<std::size_t>(candidate.index);
      const double distance = point_segment_distance(p, starts[k], ends[k]);
      if (distance < best) {
        best = distance;
        best_piece = k;
      }
    }
    const LineSegment& parent = segments[parents[best_piece]];
    distances(static_cast<Eigen::Index>(i)) = best;
    directions.row(static_cast<Eigen::Index>(i)) = (parent.end - parent.start).normalized().transpose();
  });
}

}  // namespace vcm
