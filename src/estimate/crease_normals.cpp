// src/estimate/crease_normals.cpp — see the header.
#include "vcm/estimate/crease_normals.h"

#include "common/validate.h"

#include "common/biweight.h"
#include "common/coordinate_hash.h"
#include "common/parallel.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm {
namespace {

constexpr int kReweightings = 5;
constexpr std::size_t kStartSamples = 12;
// A robust plane over a few samples tilts with whichever of them it rejects: below this many
// (half the ~50 of a default ball) the fit's normal is kept.
constexpr std::size_t kFewestSamples = 24;

// Weighted least squares of h over (1, u, v); false if undetermined.
bool solve_plane(const std::vector<Eigen::Vector3d>& coordinates, const std::vector<double>& weights,
                 Eigen::Vector3d& c) {
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < coordinates.size(); ++k) {
    if (weights[k] <= 0.0) continue;
    const Eigen::Vector3d basis(1.0, coordinates[k][0], coordinates[k][1]);
    normal_matrix += weights[k] * basis * basis.transpose();
    right += weights[k] * coordinates[k][2] * basis;
    ++used;
  }
  if (used < 3) return false;
  const Eigen::LDLT<Eigen::Matrix3d> solver(normal_matrix);
  if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 1e-12 * solver.vectorD().maxCoeff())) return false;
  c = solver.solve(right);
  return c.allFinite();
}

}  // namespace

Points crease_normals(const Points& points, const Points& normals, const Eigen::VectorXi& edge, double convolution_radius,
                      const CreaseNormalOptions& options) {
  const Eigen::Index count = points.rows();
  detail::validate_size("normals", static_cast<std::size_t>(normals.rows()), count);
  detail::validate_size("edge", static_cast<std::size_t>(edge.size()), count);
  detail::validate_positive(convolution_radius, "convolution_radius");
  if (options.max_fit_points < 3)
    throw std::invalid_argument("max_fit_points must be >= 3, got " + std::to_string(options.max_fit_points));
  detail::check_threads(options.threads);
  Points result = normals;
  if (count == 0 || edge.sum() == 0) return result;
  const KdTree tree(points);
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (edge[i] == 0) return;
    thread_local std::vector<Neighbor> samples;
    thread_local std::vector<Eigen::Vector3d> coordinates;
    thread_local std::vector<double> weights, residuals;
    const Eigen::Vector3d p = points.row(i).transpose();
    const Eigen::Vector3d n = normals.row(i).transpose();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    tree.within_radius(p, convolution_radius, samples);
    if (samples.size() < kFewestSamples) return;
    detail::keep_hashed_subset(points, static_cast<std::size_t>(options.max_fit_points), samples);
    coordinates.clear();
    for (const Neighbor& sample : samples) {
      const Eigen::Vector3d offset = (points.row(sample.index).transpose() - p) / convolution_radius;
      coordinates.emplace_back(offset.dot(t1), offset.dot(t2), offset.dot(n));
    }
    // Start from the plane of the kStartSamples nearest samples, which lie on p's own face unless p
    // is within about a spacing of the crease; a least-squares start over the whole ball would be
    // the compromise between the faces that the reweighting then keeps.
    residuals.resize(coordinates.size());
    for (std::size_t j = 0; j < coordinates.size(); ++j) residuals[j] = coordinates[j].squaredNorm();
    weights = residuals;
    const std::size_t nearest = std::min<std::size_t>(kStartSamples, weights.size()) - 1;
    std::nth_element(weights.begin(), weights.begin() + static_cast<std::ptrdiff_t>(nearest), weights.end());
    const double start_reach = weights[nearest];
    for (std::size_t j = 0; j < coordinates.size(); ++j) weights[j] = residuals[j] <= start_reach ? 1.0 : 0.0;
    Eigen::Vector3d c;
    if (!solve_plane(coordinates, weights, c)) return;
    residuals.resize(coordinates.size());
    for (int round = 0; round < kReweightings; ++round) {
      for (std::size_t j = 0; j < coordinates.size(); ++j)
        residuals[j] = std::abs(coordinates[j][2] - (c[0] + c[1] * coordinates[j][0] + c[2] * coordinates[j][1]));
      if (!detail::biweights(residuals, 1e-12, weights)) break;  // an exact plane: nothing to reweight
      Eigen::Vector3d next;
      if (!solve_plane(coordinates, weights, next)) break;
      c = next;
    }
    result.row(i) = (n - c[1] * t1 - c[2] * t2).normalized().transpose();
  });
  return result;
}

}  // namespace vcm
