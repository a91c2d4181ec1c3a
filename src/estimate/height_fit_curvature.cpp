// src/estimate/height_fit_curvature.cpp — see the header.
#include "vcm/estimate/height_fit_curvature.h"

#include "vcm/estimate/default_radii.h"

#include "estimate/validate_analysis.h"

#include "common/biweight.h"
#include "common/coordinate_hash.h"
#include "common/parallel.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The principal curvatures (signed, by the graph's upward normal) and unit directions of the
// quadric height function of `samples` about p in the frame (t1, t2, n); false if undetermined.
struct FitResult {
  Eigen::Vector2d gradient;  // (h_u, h_v) at (0, 0)
  Eigen::Vector2d curvatures;
  Eigen::Vector3d directions[2];
};

// What one sample adds to the normal equations of the basis b = (1, u, v, u², uv, v²), computed
// once for the 1 + kReweightings solves: the 15 distinct monomials of degree ≤ 4 of b bᵀ, then the
// 6 of h b. Summing 21 numbers a sample, written out, is what makes the fit cheap (a rank update
// of a 6 × 6 matrix per sample and solve was most of its time).
using SampleMoments = std::array<double, 21>;

SampleMoments sample_moments(double u, double v, double h) {
  const double uu = u * u, uv = u * v, vv = v * v;
  return {1.0, u,  v,  uu, uv, vv,                                 // row 0 of b bᵀ
          uu * u, uu * v, u * vv, vv * v,                          // u³ u²v uv² v³
          uu * uu, uu * uv, uu * vv, uv * vv, vv * vv,             // u⁴ u³v u²v² uv³ v⁴
          h, h * u, h * v, h * uu, h * uv, h * vv};
}

// The normal matrix from the summed moments S (indices as in sample_moments).
Matrix6d normal_matrix(const SampleMoments& S) {
  Matrix6d m;
  m << S[0], S[1], S[2], S[3], S[4], S[5],    //
      S[1], S[3], S[4], S[6], S[7], S[8],     //
      S[2], S[4], S[5], S[7], S[8], S[9],     //
      S[3], S[6], S[7], S[10], S[11], S[12],  //
      S[4], S[7], S[8], S[11], S[12], S[13],  //
      S[5], S[8], S[9], S[12], S[13], S[14];
  return m;
}

// Whether λ_min > 1e-10 λ_max (collinear or coplanar-in-(u, v) samples leave the quadric
// undetermined), decided as the eigenvalues decide it but mostly without them: with A = Pᵀ L D Lᵀ P
// and D > 0, A ⪰ min(D) Pᵀ L Lᵀ P, so λ_min ≥ min(D) / ‖L⁻¹‖_F², and λ_max ≤ trace A. Where that
// bound clears twice the threshold (rounding of the eigenvalues is ~1e-16 λ_max) the test passes;
// otherwise the eigenvalues decide.
bool well_conditioned(const Matrix6d& full, const Eigen::LDLT<Matrix6d>& factors) {
  const double smallest_pivot = factors.vectorD().minCoeff();
  const double trace = full.trace();
  if (smallest_pivot > 0.0) {
    const Matrix6d inverse_l = factors.matrixL().solve(Matrix6d::Identity());
    if (smallest_pivot / inverse_l.squaredNorm() > 2e-10 * trace) return true;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> spectrum(full, Eigen::EigenvaluesOnly);
  return spectrum.eigenvalues()[0] > 1e-10 * spectrum.eigenvalues()[5];
}

// Weighted least squares of h over the basis (1, u, v, u², uv, v²); false if undetermined.
bool solve_quadric(const std::vector<SampleMoments>& moments, const std::vector<double>& weights, Vector6d& c) {
  SampleMoments sums{};
  int used = 0;
  for (std::size_t k = 0; k < moments.size(); ++k) {
    const double w = weights[k];
    if (w <= 0.0) continue;
    for (std::size_t j = 0; j < sums.size(); ++j) sums[j] += w * moments[k][j];
    ++used;
  }
  if (used < 6) return false;
  const Matrix6d full = normal_matrix(sums);
  const Eigen::LDLT<Matrix6d> factors(full);
  if (!well_conditioned(full, factors)) return false;
  c = factors.solve(Vector6d(sums[15], sums[16], sums[17], sums[18], sums[19], sums[20]));
  return c.allFinite();
}

constexpr int kReweightings = 3;

bool fit_quadric(const Points& points, const std::vector<Neighbor>& samples, const Eigen::Vector3d& p, const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
                 const Eigen::Vector3d& n, double scale, FitResult& result) {
  // Coordinates divided by `scale` (≈ the fit radius) so that the normal equations' entries are
  // of order one whatever the units.
  thread_local std::vector<Eigen::Vector3d> coordinates;
  thread_local std::vector<SampleMoments> moments;
  thread_local std::vector<double> weights, residuals;
  coordinates.clear();
  moments.clear();
  for (const Neighbor& sample : samples) {
    const Eigen::Vector3d offset = (points.row(sample.index).transpose() - p) / scale;
    coordinates.emplace_back(offset.dot(t1), offset.dot(t2), offset.dot(n));
    moments.push_back(sample_moments(coordinates.back()[0], coordinates.back()[1], coordinates.back()[2]));
  }
  weights.assign(coordinates.size(), 1.0);
  Vector6d c;
  if (!solve_quadric(moments, weights, c)) return false;
  // Iteratively reweighted: samples far from the fitted graph (outliers, the far face of a crease
  // that p does not lie on) lose their weight, Gaussian noise keeps 95% efficiency.
  residuals.resize(coordinates.size());
  for (int round = 0; round < kReweightings; ++round) {
    for (std::size_t k = 0; k < coordinates.size(); ++k) {
      const double u = coordinates[k][0], v = coordinates[k][1];
      residuals[k] = std::abs(coordinates[k][2] - (c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v));
    }
    if (!detail::biweights(residuals, 1e-12, weights)) break;  // an exact fit: nothing to reweight
    Vector6d next;
    if (!solve_quadric(moments, weights, next)) break;  // keep the previous fit
    c = next;
  }
  // h = c0 + c1 u + c2 v + c3 u² + c4 uv + c5 v² in scaled units: the gradient is dimensionless,
  // the Hessian is divided by `scale` once to return to the input units.
  const Eigen::Vector2d gradient(c[1], c[2]);
  Eigen::Matrix2d hessian;
  hessian << 2.0 * c[3], c[4], c[4], 2.0 * c[5];
  hessian /= scale;
  const Eigen::Matrix2d first_form = Eigen::Matrix2d::Identity() + gradient * gradient.transpose();
  const Eigen::Matrix2d second_form = hessian / std::sqrt(1.0 + gradient.squaredNorm());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> shape(second_form, first_form);
  if (shape.info() != Eigen::Success) return false;
  result.gradient = gradient;
  result.curvatures = shape.eigenvalues();
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector2d x = shape.eigenvectors().col(j);
    // The parameter direction x lifted onto the graph: x₀ (t1 + h_u n) + x₁ (t2 + h_v n).
    result.directions[j] = (x[0] * (t1 + gradient[0] * n) + x[1] * (t2 + gradient[1] * n)).normalized();
  }
  return result.curvatures.allFinite();
}

}  // namespace

std::vector<int> probe_ball_counts(const KdTree& tree, const Points& points, double radius) {
  std::vector<int> counts;
  std::vector<Neighbor> found;
  for (const Eigen::Index row : probe_rows(points.rows())) {
    tree.within_radius(points.row(row).transpose(), radius, found);
    counts.push_back(static_cast<int>(found.size()));
  }
  return counts;
}

int typical_ball_count(const Points& points, double radius) {
  if (points.rows() == 0) return 0;
  return median_ball_count(probe_ball_counts(KdTree(points), points, radius));
}

int median_ball_count(std::vector<int> counts) {
  if (counts.empty()) return 0;
  std::nth_element(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2), counts.end());
  return counts[counts.size() / 2];
}

HeightFit height_fit_curvature(const Points& points, const Analysis& analysis, double convolution_radius,
                               const Curvature& fallback, const HeightFitOptions& options) {
  const Eigen::Index count = points.rows();
  detail::validate_analysis(analysis, count);
  for (const Eigen::Index rows : {fallback.k1.rows(), fallback.k2.rows(), fallback.d1.rows(), fallback.d2.rows()})
    detail::validate_size("fallback", static_cast<std::size_t>(rows), count);
  if (options.kernel != Kernel::Knn) detail::validate_positive(convolution_radius, "convolution_radius");
  if (options.kernel == Kernel::Knn && options.neighbor_count < 6)
    throw std::invalid_argument("neighbor_count must be >= 6 for a quadric fit, got " +
                                std::to_string(options.neighbor_count));
  if (options.max_fit_points < 6)
    throw std::invalid_argument("max_fit_points must be >= 6, got " + std::to_string(options.max_fit_points));
  detail::check_threads(options.threads);

  HeightFit fitted{fallback, analysis.normals, Eigen::VectorXi::Zero(count)};
  Curvature& result = fitted.curvature;
  if (count == 0) return fitted;
  const KdTree tree(points);
  // Where B(p, r) holds fewer samples than a typical ball (open borders, sparse parts), the fit
  // takes that many nearest ones: a one-sided ball of half the samples would double the variance
  // of the gradient at p, which sits at the edge of the fitted region there.
  const int typical_count = options.kernel == Kernel::Knn ? 0
                            : options.typical_ball_count ? *options.typical_ball_count
                                                         : typical_ball_count(points, convolution_radius);
  // The nearest samples stop at 2r: the fit of p then depends on the samples within 2r only, so
  // that a part of the cloud with a halo that wide (pipeline/tiles.h) fits p as the whole does.
  const double farthest_squared = 4.0 * convolution_radius * convolution_radius;
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
    thread_local std::vector<Neighbor> samples;
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::Vector3d p = points.row(i).transpose();
    double scale = convolution_radius;
    if (options.kernel == Kernel::Knn) {
      tree.nearest(p, options.neighbor_count, samples);
      scale = std::sqrt(samples.back().squared_distance);
    } else {
      tree.within_radius(p, convolution_radius, samples);
      if (static_cast<int>(samples.size()) < typical_count) {
        tree.nearest(p, typical_count, samples);  // sorted by distance
        while (!samples.empty() && samples.back().squared_distance > farthest_squared) samples.pop_back();
        if (samples.empty()) return;
        scale = std::sqrt(samples.back().squared_distance);
      }
    }
    if (!(scale > 0.0)) return;
    detail::keep_hashed_subset(points, static_cast<std::size_t>(options.max_fit_points), samples);
    const Eigen::Vector3d n = analysis.normals.row(i).transpose();
    const Eigen::Vector3d t1 = analysis.middle_directions.row(i).transpose();
    const Eigen::Vector3d t2 = n.cross(t1);
    FitResult fit;
    if (!fit_quadric(points, samples, p, t1, t2, n, scale, fit)) return;
    const int larger = std::abs(fit.curvatures[0]) >= std::abs(fit.curvatures[1]) ? 0 : 1;
    result.k1[i] = std::abs(fit.curvatures[larger]);
    result.k2[i] = std::abs(fit.curvatures[1 - larger]);
    Eigen::Vector3d d1 = fit.directions[larger] - fit.directions[larger].dot(n) * n;
    d1 = d1.squaredNorm() > 0.0 ? d1.normalized() : t1;
    result.d1.row(i) = d1.transpose();
    result.d2.row(i) = n.cross(d1).transpose();
    result.mean_abs_curvature[i] = result.k1[i] + result.k2[i];
    fitted.normals.row(i) = (n - fit.gradient[0] * t1 - fit.gradient[1] * t2).normalized().transpose();
    fitted.fitted[i] = 1;
  });
  return fitted;
}

}  // namespace vcm
