// src/estimate/default_radii.cpp — see the header.
#include "vcm/estimate/default_radii.h"

#include "vcm/spatial/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vcm {

std::vector<Eigen::Index> probe_rows(Eigen::Index point_count) {
  const Eigen::Index probes = std::min<Eigen::Index>(1000, point_count);
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(probes));
  for (Eigen::Index k = 0; k < probes; ++k) rows[static_cast<std::size_t>(k)] = k * point_count / probes;
  return rows;
}

SuggestedRadii radii_from_probe_distances(std::vector<double> distances, double offset_factor) {
  if (distances.empty()) throw std::invalid_argument("points: at least 2 are needed to derive radii");
  std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2), distances.end());
  double radius = distances[distances.size() / 2];
  // Many duplicates: fall back on the largest distance seen.
  if (!(radius > 0.0)) radius = *std::max_element(distances.begin(), distances.end());
  if (!(radius > 0.0)) throw std::invalid_argument("points: all sampled points coincide; give the radii explicitly");
  return SuggestedRadii{radius, offset_factor * radius};
}

std::vector<double> probe_neighbor_distances(const KdTree& tree, const Points& points, int neighbor_count) {
  std::vector<double> distances;
  std::vector<Neighbor> neighbors;
  for (const Eigen::Index row : probe_rows(points.rows())) {
    tree.nearest(points.row(row).transpose(), neighbor_count, neighbors);
    distances.push_back(std::sqrt(neighbors.back().squared_distance));
  }
  return distances;
}

SuggestedRadii suggest_radii(const Points& points, int neighbor_count, double offset_factor) {
  if (points.rows() < 2) throw std::invalid_argument("points: at least 2 are needed to derive radii");
  return radii_from_probe_distances(probe_neighbor_distances(KdTree(points), points, neighbor_count), offset_factor);
}

}  // namespace vcm
