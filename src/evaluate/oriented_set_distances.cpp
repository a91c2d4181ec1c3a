// src/evaluate/oriented_set_distances.cpp — δ∞, δ₁, α₁ of the paper's §7.3.1 with a kd-tree.
#include "vcm/evaluate/oriented_set_distances.h"

#include "vcm/spatial/kd_tree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vcm {

double line_angle_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (!a.allFinite() || !b.allFinite() || a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0)
    return kUnset;
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  return std::atan2(u.cross(v).norm(), std::abs(u.dot(v))) * 180.0 / 3.14159265358979323846;
}

OrientedSetDistances oriented_set_distances(const OrientedSet& from, const OrientedSet& to) {
  if (from.positions.rows() != from.directions.rows() || to.positions.rows() != to.directions.rows())
    throw std::invalid_argument("oriented_set_distances: positions and directions differ in rows");
  OrientedSetDistances result;
  result.from_count = static_cast<std::size_t>(from.positions.rows());
  result.to_count = static_cast<std::size_t>(to.positions.rows());
  if (result.from_count == 0 || result.to_count == 0) return result;
  const KdTree tree(to.positions);
  double largest = 0.0, distance_sum = 0.0, angle_sum = 0.0;
  std::size_t angle_count = 0;
  for (Eigen::Index i = 0; i < from.positions.rows(); ++i) {
    const Neighbor nearest = tree.nearest(from.positions.row(i).transpose());
    const double distance = std::sqrt(nearest.squared_distance);
    largest = std::max(largest, distance);
    distance_sum += distance;
    const double angle = line_angle_degrees(from.directions.row(i).transpose(),
                                            to.directions.row(nearest.index).transpose());
    if (!std::isnan(angle)) {
      angle_sum += angle;
      ++angle_count;
    }
  }
  result.half_hausdorff = largest;  // δ∞(C, C′)
  result.mean_distance = distance_sum / static_cast<double>(result.from_count);  // δ₁(C, C′)
  if (angle_count > 0) result.mean_angle_degrees = angle_sum / static_cast<double>(angle_count);  // α₁
  return result;
}

}  // namespace vcm
