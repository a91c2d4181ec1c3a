// src/estimate/default_radii.cpp — see the header.
#include "vcm/estimate/default_radii.h"

#include "vcm/spatial/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vcm {

SuggestedRadii suggest_radii(const Points& points, int neighbor_count, double offset_factor) {
  if (points.rows() < 2) throw std::invalid_argument("points: at least 2 are needed to derive radii");
  const KdTree tree(points);
  const Eigen::Index samples = std::min<Eigen::Index>(1000, points.rows());
  std::vector<double> distances;
  std::vector<Neighbor> neighbors;
  for (Eigen::Index k = 0; k < samples; ++k) {
    const Eigen::Index i = k * points.rows() / samples;
    tree.nearest(points.row(i).transpose(), neighbor_count, neighbors);
    distances.push_back(std::sqrt(neighbors.back().squared_distance));
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  double radius = distances[distances.size() / 2];
  if (!(radius > 0.0)) {
    // Many duplicates: fall back on the largest distance seen.
    radius = *std::max_element(distances.begin(), distances.end());
  }
  if (!(radius > 0.0)) throw std::invalid_argument("points: all sampled points coincide; give the radii explicitly");
  return SuggestedRadii{radius, offset_factor * radius};
}

}  // namespace vcm
