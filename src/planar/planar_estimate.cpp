// src/planar/planar_estimate.cpp — see include/vcm/planar/planar_estimate.h.
//
// Steps: (1) V∗χ_r by convolve_nd (ball); (2) eigenpairs, normals, edge scores, corners;
// (3) curvature: the convolved cross-normal part of every cell removed (one more convolution),
// then the exact circle inversion of l2/l1.
#include "vcm/planar/planar_estimate.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "vcm/montecarlo/convolve_nd.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

CovarianceListNd to_nd(const CovarianceList2& matrices) {
  CovarianceListNd result(matrices.size());
  for (std::size_t i = 0; i < matrices.size(); ++i) result[i] = matrices[i];
  return result;
}

// Eigenpairs of a symmetric 2×2 matrix, sorted l1 ≥ l2.
struct Eigen2 {
  Eigen::Vector2d values;
  Eigen::Vector2d first;  // e1
};
Eigen2 eigen2(const Eigen::Matrix2d& matrix) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
  solver.computeDirect(matrix);
  return {Eigen::Vector2d(solver.eigenvalues()[1], solver.eigenvalues()[0]), solver.eigenvectors().col(1)};
}

}  // namespace

double planar_curvature_from_ratio(double ratio, double convolution_radius) {
  detail::validate_positive(convolution_radius, "convolution_radius");
  if (!(ratio > 0.0)) return 0.0;
  // f(a) = (2a − sin 2a)/(2a + sin 2a) increases from 0 to 1 on [0, π/2]; beyond, the arc is more
  // than a half circle, the tangential eigenvalue is the larger one and e1 is no longer the normal.
  if (ratio >= 1.0) return std::numbers::sqrt2 / convolution_radius;
  // Bisection to the last bit.
  auto f = [](double a) {
    if (a < 1e-4) return a * a / 3.0 * (1.0 - a * a / 15.0);  // series: avoids cancellation
    return (2.0 * a - std::sin(2.0 * a)) / (2.0 * a + std::sin(2.0 * a));
  };
  double low = 0.0, high = 0.5 * std::numbers::pi;
  for (int iteration = 0; iteration < 200 && high - low > 1e-17 * high; ++iteration) {
    const double middle = 0.5 * (low + high);
    (f(middle) < ratio ? low : high) = middle;
  }
  return 2.0 * std::sin(0.25 * (low + high)) / convolution_radius;  // chord r = 2ρ sin(a/2)
}

double planar_corner_threshold(double angle) { return 0.5 * (angle - std::sin(angle)) / angle; }

double planar_corner_score(double angle, double radius_ratio) {
  const double sides = 16.0 / 3.0 * radius_ratio;
  const double half_sine = std::sin(0.5 * angle);
  return ((angle - std::sin(angle)) + sides * half_sine * half_sine) / (2.0 * angle + sides);
}

PlanarEstimate planar_estimate(const Points2& points, const CovarianceList2& vcm, double convolution_radius,
                               const PlanarEstimateOptions& options) {
  detail::validate_size("vcm", vcm.size(), points.rows());
  detail::validate_positive(convolution_radius, "convolution_radius");
  if (!(options.min_angle_degrees > 0.0 && options.min_angle_degrees <= 180.0))
    throw std::invalid_argument("min_angle_degrees must lie in (0, 180], got " + std::to_string(options.min_angle_degrees));
  const auto count = static_cast<std::size_t>(points.rows());
  const PointsNd points_nd = points;
  const ConvolveNdOptions ball{.kernel = Kernel::Ball, .threads = options.threads};

  // (1) eq. 2.2
  const CovarianceListNd convolved = convolve_nd(points_nd, to_nd(vcm), convolution_radius, ball);

  // (2) §6: normal = e1; Lemma 7.2 / §7.2 step 2c: edge_score = l2/(l1+l2).
  PlanarEstimate estimate;
  estimate.normals.resize(points.rows(), 2);
  estimate.eigenvalues.resize(points.rows(), 2);
  estimate.curvatures.resize(points.rows());
  estimate.edge_scores.resize(points.rows());
  estimate.corners.resize(points.rows());
  const double threshold = planar_corner_threshold(options.min_angle_degrees * std::numbers::pi / 180.0);
  const Eigen::RowVector2d centroid = count > 0 ? Eigen::RowVector2d(points.colwise().mean()) : Eigen::RowVector2d::Zero();
  std::vector<Eigen::Vector2d> axes(count);
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t i) {
    const auto row = static_cast<Eigen::Index>(i);
    const Eigen2 pair = eigen2(convolved[i]);
    Eigen::Vector2d normal = pair.first;
    if ((points.row(row) - centroid).dot(normal) < 0.0) normal = -normal;
    axes[i] = normal;
    estimate.normals.row(row) = normal.transpose();
    estimate.eigenvalues.row(row) = pair.values.transpose();
    const double total = pair.values.sum();
    estimate.edge_scores[row] = total > 0.0 ? pair.values[1] / total : 0.0;
    estimate.corners[row] = estimate.edge_scores[row] >= threshold ? 1 : 0;
  });

  // (3) Curvature: paper, eigenvalues of V∗χ; here, of V∗χ − Σ_q χ P_q V(q) P_q (the needle model
  // of eq. 6.8 with each cell's own width removed), docs/method.md "Planar curves".
  CovarianceListNd corrected = convolved;
  if (options.remove_cell_thickness) {
    CovarianceListNd across(count);
    for (std::size_t q = 0; q < count; ++q) {
      const Eigen::Matrix2d projection = Eigen::Matrix2d::Identity() - axes[q] * axes[q].transpose();
      across[q] = projection * vcm[q] * projection;
    }
    const CovarianceListNd thickness = convolve_nd(points_nd, across, convolution_radius, ball);
    for (std::size_t i = 0; i < count; ++i) corrected[i] -= thickness[i];
  }
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t i) {
    const Eigen2 pair = eigen2(corrected[i]);
    const double ratio = pair.values[0] > 0.0 ? std::max(0.0, pair.values[1]) / pair.values[0] : 0.0;
    estimate.curvatures[static_cast<Eigen::Index>(i)] = planar_curvature_from_ratio(ratio, convolution_radius);
  });
  return estimate;
}

}  // namespace vcm
