// src/estimate/curvature.cpp — §6, eq. 6.10, with the corrections derived in docs/method.md.
#include "vcm/estimate/curvature.h"
#include "estimate/second_order_inversion.h"

#include "estimate/validate_analysis.h"

#include "common/parallel.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm {
namespace detail {

Eigen::Vector2d invert_second_order(const Eigen::Vector2d& measured, Kernel kernel) {
  // εᵢ(u) = (a uᵢ + a uⱼ + b √(uᵢuⱼ)) / d: the relative r² correction of the expansion of
  // ∫_{B(p,r)∩S} χ n nᵀ dA in docs/method.md, for the 4th-order model that is exact on spheres
  // (c40 = c04 = 3κ³, c22 = κ³) and cylinders; the κ₁κ₂ term is taken with |κ₁κ₂| (the VCM does
  // not see the sign of K; the sign costs 4|κ₁κ₂|r²/96 relative on l/l1, ball).
  const bool hat = kernel == Kernel::Hat;
  const double a = hat ? 291.0 : 15.0, b = hat ? 26.0 : 2.0, d = hat ? 504.0 : 24.0;
  const Eigen::Vector2d m = measured.cwiseMax(0.0);
  Eigen::Vector2d u = m;
  // Fixed point u ← m / (1 + ε(u)): a contraction (|∂| ≤ 0.45 for m ≤ 1), 40 steps reach 1e-14.
  for (int iteration = 0; iteration < 40; ++iteration) {
    const double cross = b * std::sqrt(u[0] * u[1]);
    const Eigen::Vector2d next(m[0] / (1.0 + (a * u[0] + a * u[1] + cross) / d),
                               m[1] / (1.0 + (a * u[1] + a * u[0] + cross) / d));
    if ((next - u).cwiseAbs().maxCoeff() <= 1e-15 * std::max(1e-300, m.maxCoeff())) return next;
    u = next;
  }
  return u;
}

}  // namespace detail

namespace {

// Reassembles the convolved matrix from its eigenpairs (analyze keeps them, not the matrix).
Covariance from_analysis(const Analysis& analysis, Eigen::Index i) {
  const Eigen::Vector3d e1 = analysis.normals.row(i).transpose();
  const Eigen::Vector3d e2 = analysis.middle_directions.row(i).transpose();
  const Eigen::Vector3d e3 = analysis.edge_directions.row(i).transpose();
  return analysis.eigenvalues(i, 0) * e1 * e1.transpose() + analysis.eigenvalues(i, 1) * e2 * e2.transpose() +
         analysis.eigenvalues(i, 2) * e3 * e3.transpose();
}

}  // namespace

Curvature curvature(const Points& points, const CovarianceList& vcm, const Analysis& analysis,
                    double convolution_radius, const CurvatureOptions& options) {
  const Eigen::Index count = points.rows();
  detail::validate_size("vcm", vcm.size(), count);
  detail::validate_analysis(analysis, count);
  if (options.kernel != Kernel::Knn) detail::validate_positive(convolution_radius, "convolution_radius");
  if (options.kernel == Kernel::Knn && options.neighbor_count < 1)
    throw std::invalid_argument("neighbor_count must be >= 1, got " + std::to_string(options.neighbor_count));
  detail::check_threads(options.threads);

  // Finite density: Σ_q χ P_q V(q) P_q, the part of each cell's moment across its own normal.
  CovarianceList thickness;
  if (options.remove_cell_thickness && count > 0) {
    CovarianceList projected(vcm.size());
    detail::for_each_index(vcm.size(), options.threads, nullptr, [&](std::size_t k) {
      const Eigen::Vector3d n = analysis.normals.row(static_cast<Eigen::Index>(k)).transpose();
      const Covariance across = Covariance::Identity() - n * n.transpose();
      projected[k] = across * vcm[k] * across;
    });
    thickness = convolve(points, projected, options.kernel == Kernel::Knn ? 1.0 : convolution_radius,
                         {.kernel = options.kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
  }

  // Knn: the k nearest samples of p are those of B(p, r_k), r_k the distance to the k-th one.
  Eigen::VectorXd radius = Eigen::VectorXd::Constant(count, convolution_radius);
  if (options.kernel == Kernel::Knn && count > 0) {
    const KdTree tree(points);
    detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
      thread_local std::vector<Neighbor> nearest;
      const auto i = static_cast<Eigen::Index>(k);
      tree.nearest(points.row(i).transpose(), options.neighbor_count, nearest);
      radius[i] = std::sqrt(nearest.back().squared_distance);
    });
  }

  // eq. 6.10: l_{i+1}/l1 ≈ c κᵢ² r², c = 1/4 for the ball, 3/20 for the hat (docs/method.md).
  const double constant = options.kernel == Kernel::Hat ? 3.0 / 20.0 : 0.25;
  Curvature result;
  result.k1.resize(count);
  result.k2.resize(count);
  result.d1.resize(count, 3);
  result.d2.resize(count, 3);
  result.mean_abs_curvature.resize(count);
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    Covariance m = from_analysis(analysis, i);
    // Eigenvalues within rounding of 0 (of m before the noise's thickness is subtracted) count as
    // 0: their square roots below would turn rounding into curvature (1e-16 of l1 gives κ ≈ 1e-8/r,
    // the same bits in a tile and in core as any rounding difference of V would move).
    const double rounding = 1e-13 * m.cwiseAbs().maxCoeff();
    if (!thickness.empty()) m -= thickness[k];
    const Eigen::SelfAdjointEigenSolver<Covariance> solver(m);
    const Eigen::Vector3d l = solver.eigenvalues();  // ascending: l3, l2, l1
    Eigen::Vector3d n = solver.eigenvectors().col(2);
    if (n.dot(analysis.normals.row(i).transpose()) < 0.0) n = -n;
    const Eigen::Vector3d d1 = solver.eigenvectors().col(1);
    result.d1.row(i) = d1.transpose();
    result.d2.row(i) = n.cross(d1).transpose();
    double k1 = 0.0, k2 = 0.0;
    if (l[2] > 0.0 && radius[i] > 0.0) {
      Eigen::Vector2d u(l[1] > rounding ? l[1] / l[2] : 0.0, l[0] > rounding ? l[0] / l[2] : 0.0);
      if (options.second_order) u = detail::invert_second_order(u, options.kernel);
      k1 = std::sqrt(u[0] / constant) / radius[i];
      k2 = std::sqrt(u[1] / constant) / radius[i];
    }
    result.k1[i] = k1;
    result.k2[i] = std::min(k1, k2);
    result.mean_abs_curvature[i] = k1 + result.k2[i];
  });
  return result;
}

}  // namespace vcm
