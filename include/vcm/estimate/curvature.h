// include/vcm/estimate/curvature.h — principal curvatures and directions from the convolved VCM
// (paper §6, eq. 6.8–6.10), with the finite-r, finite-R and finite-density corrections of
// docs/method.md, "Principal curvatures".
#pragma once

#include "vcm/covariance/convolve.h"
#include "vcm/estimate/analyze.h"
#include "vcm/types.h"

namespace vcm {

/// Per-point principal curvatures, one row per point.
struct Curvature {
  Eigen::VectorXd k1;                  //!< #P: larger principal curvature magnitude |κ₁|, ≥ 0
  Eigen::VectorXd k2;                  //!< #P: smaller magnitude |κ₂|, 0 ≤ k2 ≤ k1
  Points d1;                           //!< #P by 3: unit principal direction of k1 (e2, §6)
  Points d2;                           //!< #P by 3: unit principal direction of k2 (e3), d2 = n × d1
  Eigen::VectorXd mean_abs_curvature;  //!< #P: k1 + k2 (Fig. 9)
};

/// Options of curvature(); the defaults live here and nowhere else.
struct CurvatureOptions {
  Kernel kernel = Kernel::Ball;  //!< the kernel `analysis` was convolved with (Ball, Hat or Knn)
  int neighbor_count = 50;       //!< k, for Kernel::Knn only (as given to convolve)
  /// Subtract the convolved tangential second moment of each Voronoi cell in its own frame,
  /// Σ_q χ(q − p) P_q V(q) P_q with P_q = I − n_q n_qᵀ (n_q = analysis.normals row q). At finite
  /// sampling density the cross-section of every cell adds ≈ c δ²/R² (δ the spacing) to both
  /// l2/l1 and l3/l1, independently of the curvature: +8% on k for 20k points on the unit sphere
  /// with R = 0.5, r = 0.2 (docs/method.md). Costs one more convolution.
  bool remove_cell_thickness = true;
  /// Invert the second-order expansion (docs/method.md) instead of the leading term of eq. 6.10:
  /// exact to O(r⁴κ⁴) on spheres and cylinders (the cap, not the disc, of B(p,r) ∩ S).
  bool second_order = true;
  int threads = 0;  //!< 0 = all cores; results do not depend on it
};

/// Principal curvatures from the eigenvalues of the convolved VCM (§6, eq. 6.10). At a smooth
/// point, for the ball kernel of radius r = convolution_radius,
///   V∗χ_r(p) ≈ (2π/3) R³ r² [n nᵀ + (r²/4) Σᵢ κᵢ² Pᵢ Pᵢᵀ],
/// so l2/l1 ≈ κ₁² r²/4 and l3/l1 ≈ κ₂² r²/4 (hat kernel max(0, 1 − |y|/r): 3κᵢ² r²/20; knn: the
/// ball constants with r = the distance to the k-th nearest sample of p). The eigenvalues are
/// those of analysis's matrix, less the cell-thickness term if options.remove_cell_thickness,
/// and the ratios are inverted through the second-order expansion if options.second_order.
/// The VCM sees κᵢ² only: k1, k2 are magnitudes, and the sign of the Gaussian curvature is not
/// recovered. At sharp edges and corners the values are large and mean no curvature (§7).
/// A negative tangential eigenvalue after the subtraction (noise) counts as 0; a point whose l1
/// is not positive gets k1 = k2 = 0 (it cannot happen for matrices from compute_vcm/convolve).
///
/// @param[in] points              #P by 3, the cloud that `vcm` belongs to
/// @param[in] vcm                 #P matrices V(p) from compute_vcm (unconvolved)
/// @param[in] analysis            analyze(points, convolve(points, vcm, r, {kernel ...}))
/// @param[in] convolution_radius  r > 0 of that convolution (ignored by Kernel::Knn)
/// @param[in] options             kernel, corrections, threads
/// @return the per-point Curvature; d1 = e2 and d2 = e3 of the (corrected) matrix
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0 (Ball, Hat) or
///         k < 1 (Knn)
/// \see analyze, docs/method.md "Principal curvatures"
[[nodiscard]] Curvature curvature(const Points& points, const CovarianceList& vcm,
                                  const Analysis& analysis, double convolution_radius,
                                  const CurvatureOptions& options = {});

}  // namespace vcm
