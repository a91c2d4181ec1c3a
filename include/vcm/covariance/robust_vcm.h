// include/vcm/covariance/robust_vcm.h — the δ-VCM: the Voronoi covariance measure of the distance
// to the empirical measure (paper §9, future work; Cuel, Lachaud, Mérigot, Thibert, "Robust
// geometry estimation using the generalized Voronoi covariance measure", SIIMS 2015).
//
// In: a cloud C (#P by 3, outliers allowed), an offset radius R and a neighbour count k.
// Out: one 3×3 matrix per point, to be convolved and analysed like compute_vcm()'s.
//
// With δ = d_{μ,k}, the distance to the empirical measure μ of C with mass parameter k/#P,
//   δ²(x) = (1/k) Σ_{i=1..k} |x − p_i(x)|²      (p_1(x), ..., p_k(x) the k nearest samples of x),
// the projection onto the nearest sample becomes x ↦ b(x), the barycentre of the k nearest
// samples (½∇δ²(x) = x − b(x)), and the offset {d_C ≤ R} becomes {δ ≤ R}:
//   V_δ(A) = ∫_{δ ≤ R, b(x) ∈ A} (x − b(x))(x − b(x))ᵀ dx.
// An outlier moves b by 1/k of its offset and δ² by 1/k of its squared distance, so a few
// outliers among the k neighbours no longer cut the samples' cells (plain VCM: k = 1).
//
// How it is computed (docs/method.md, "δ-VCM"): {δ ≤ R} ⊂ {d_C ≤ R} = ∪_p Vor_C(p) ∩ B(p,R), so
// the integral is a sum over the exact Voronoi cells (Delaunay neighbours, as compute_vcm), and
// each cell ∩ ball is integrated on the lattice o + h·ℤ³ (o the lowest corner of the cloud's
// bounding box, h = grid_spacing): every node inside the cell (ties on a bisector go to the
// lexicographically smaller site) and the ball, with δ ≤ R there, adds h³ (x − b)(x − b)ᵀ. One
// k-nearest query per node gives b(x) and δ(x); the node's mass is given to the one of those k
// samples nearest to b(x) (it moves by at most δ(x), in practice by about the sample spacing,
// far below r). So this is a quadrature, not exact: with k = 1 it converges to compute_vcm() as
// h → 0 (tests/covariance/robust_vcm_test.cpp prints the error). A uniform lattice, not rays
// from p: the cells of surface samples are needles of length 2R and width ~ the spacing, which
// uniform directions from p almost never hit far out, where most of V(p) lies.
// Cost: one k-nearest query per node of the offset {d_C ≤ R}, i.e. volume/h³ in all
// (surface area A: ≈ 2RA/h³), plus compute_vcm's Delaunay triangulation; docs/benchmarks.md.
#pragma once

#include "vcm/types.h"

namespace vcm {

/// Options of compute_robust_vcm(); the defaults live here and nowhere else.
struct RobustVcmOptions {
  int neighbor_count = 10;   //!< k of d_{μ,k}: 1 = plain VCM; about the number of outliers to outvote + 1
  double grid_spacing = 0.0; //!< h of the quadrature lattice; 0 = R/40. Error and cost: see above
  int threads = 0;           //!< 0 = all cores; results are identical for any count
  ProgressCallback progress = nullptr;  //!< called from the calling thread only
};

/// δ-VCM of every point (see the file comment), offset radius R = offset_radius.
///
/// @param[in] points         #P by 3, one row per point, any order, #P >= max(4, k)
/// @param[in] offset_radius  R > 0, in the units of points; the same range as compute_vcm
/// @param[in] options        k, lattice spacing, threads, progress
/// @return #P symmetric positive semi-definite matrices, entry i the δ-VCM mass carried to
///         points.row(i). Bit-identical copies of a point share their mass equally.
/// @throws std::invalid_argument naming the parameter on #P < max(4, k), R out of range,
///         k < 1, grid_spacing < R/1000 (and not 0) or a non-finite coordinate
[[nodiscard]] CovarianceList compute_robust_vcm(const Points& points, double offset_radius,
                                                const RobustVcmOptions& options = {});

}  // namespace vcm
