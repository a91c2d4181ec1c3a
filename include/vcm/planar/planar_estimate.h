// include/vcm/planar/planar_estimate.h — normals, curvature and corners of a sampled planar curve
// from its VCM (paper §2.1 and Fig. 2; §6 eq. 6.10 and §7 Lemma 7.2 in the plane).
//
// In: #P by 2 points, their exact V(p) (planar_vcm) and a convolution radius r. Out: per point
// the unit normal e1, the eigenvalues l1 ≥ l2 of the convolved VCM, the curvature magnitude k,
// edge_score = l2/(l1+l2) and corner = 1 where edge_score ≥ the threshold of a smallest angle.
#pragma once

#include "vcm/planar/planar_vcm.h"

namespace vcm {

/// Options of planar_estimate(); the defaults live here and nowhere else.
struct PlanarEstimateOptions {
  /// Corners: edge_score ≥ planar_corner_threshold(min_angle_degrees), the score of a corner of
  /// that external angle (the angle between the two one-sided normals) as r/R → 0.
  double min_angle_degrees = 30.0;
  /// Curvature only: subtract Σ_q χ P_q V(q) P_q, P_q = I − n_q n_qᵀ (the width of each cell
  /// across its own normal), as curvature.h does in 3D (docs/method.md, "Planar curves").
  bool remove_cell_thickness = true;
  int threads = 0;  //!< 0 = all cores; results do not depend on it
};

/// Per-point estimates, one row per point.
struct PlanarEstimate {
  Points2 normals;                                                         //!< #P by 2: e1, oriented away from the centroid
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> eigenvalues;   //!< #P by 2: l1 ≥ l2 of V∗χ_r
  Eigen::VectorXd curvatures;   //!< #P: |κ| (planar_curvature_from_ratio of the corrected l2/l1)
  Eigen::VectorXd edge_scores;  //!< #P: l2/(l1+l2) of V∗χ_r; 0 when l1 + l2 = 0
  Eigen::VectorXi corners;      //!< #P: 1 if edge_score ≥ planar_corner_threshold(min angle)
};

/// Convolves V with the ball kernel (eq. 2.2, V∗χ_r(p) = Σ_{q ∈ C ∩ B(p,r)} V(q)), diagonalises
/// every matrix, and derives curvature and corners.
///
/// Curvature, the 2D analogue of eq. 6.10 (docs/method.md): for R below the reach,
///   V∗χ_r(p) ≈ (2R³/3) ∫_{C ∩ B(p,r)} n nᵀ ds, so on a circle of radius ρ, with a = 2 asin(r/2ρ)
///   the half-angle of the arc in B(p,r): l2/l1 = (2a − sin 2a)/(2a + sin 2a) = κ²r²/3 + O(κ⁴r⁴);
/// the ratio is inverted exactly for a (planar_curvature_from_ratio), so k is exact on circles.
/// Corners (Fig. 2(b), Lemma 7.2): the cell of a corner with external angle α is the wedge of
/// angle α, whose eigenvalues are R⁴/8 (α ± sin α): edge_score → ½(α − sin α)/α as r/R → 0.
///
/// @param[in] points              #P by 2, the cloud that `vcm` belongs to
/// @param[in] vcm                 #P matrices from planar_vcm
/// @param[in] convolution_radius  r > 0
/// @param[in] options             min angle, correction, threads
/// @return the per-point PlanarEstimate
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0 or the angle is
///         not in (0°, 180°]
[[nodiscard]] PlanarEstimate planar_estimate(const Points2& points, const CovarianceList2& vcm,
                                             double convolution_radius, const PlanarEstimateOptions& options = {});

/// |κ| from the measured ratio m = l2/l1 of the ball-convolved VCM: solves
/// (2a − sin 2a)/(2a + sin 2a) = m for a ∈ [0, π/2] and returns 2 sin(a/2)/r (exact on a circle of
/// radius ρ ≥ r/√2, where the arc in B(p,r) is at most a half circle; m ≥ 1 gives √2/r). Leading
/// order: √(3m)/r.
[[nodiscard]] double planar_curvature_from_ratio(double ratio, double convolution_radius);

/// ½(α − sin α)/α: the corner score of external angle α (radians) as r/R → 0 (Lemma 7.2).
[[nodiscard]] double planar_corner_threshold(double angle);

/// The corner score at the vertex of a corner of external angle α at finite ρ = r/R, to first
/// order (docs/method.md): [(α − sin α) + (16/3)ρ sin²(α/2)] / [2α + (16/3)ρ].
[[nodiscard]] double planar_corner_score(double angle, double radius_ratio);

}  // namespace vcm
