// include/vcm/montecarlo/ray_vcm.h — a variance-reduced VCM in any dimension: per point, integrate
// the cell along rays (§2.2 eq. 2.1 in polar coordinates), with stratified directions.
//
// In: a cloud C (#P by d), an offset radius R, a number of directions per point and a seed.
// Out: one d×d matrix per point, an unbiased estimate of V(p) of eq. 2.1 (the quantity compute_vcm
// returns in 3D and monte_carlo_vcm estimates). Only nearest-neighbour queries are used.
#pragma once

#include "vcm/montecarlo/points_nd.h"
#include "vcm/types.h"

#include <cstdint>

namespace vcm {

/// Options of ray_vcm(); the defaults live here and nowhere else.
struct RayVcmOptions {
  int direction_count = 256;  //!< M, certified rays per point (each costs ≥ 1 nearest-neighbour query)
  int clip_direction_count = -1;  //!< M_c, rays of the control variate per point (first clips only,
                                  //!< no query); -1 = 16·M, 0 = no control variate
  int neighbor_count = 0;     //!< nearest samples clipped first (0 = 8·d); the exit point of each
                              //!< ray is then certified by a nearest-neighbour query, so any value
                              //!< gives the exact ρ(ω) (a larger one saves certificate queries)
  std::uint64_t seed = 1;     //!< point i draws from a generator seeded by (seed, i) only
  int threads = 0;            //!< 0 = all cores; the result is bit-identical for every count
  ProgressCallback progress = nullptr;  //!< called from the calling thread only
};

/// V(p) by rays. Vor(p) is convex and contains p, so in polar coordinates about p
///   V(p) = ∫_{S^{d−1}} ∫_0^{min(ρ(ω),R)} t² ωωᵀ t^{d−1} dt dω = ∫_{S^{d−1}} ωωᵀ min(ρ(ω),R)^{d+2}/(d+2) dω,
/// ρ(ω) the distance from p to the boundary of Vor(p) along ω. The radial integral is exact, so
/// only the direction is sampled: the estimate is (|S^{d−1}|/M) Σⱼ ωⱼωⱼᵀ min(ρ(ωⱼ),R)^{d+2}/(d+2).
///
/// Control variate: let ρ̃(ω) be the exit from the cell clipped by the first samples only (no
/// query, a few flops per sample) and f̃ the same integrand with ρ̃. Then
///   V̂ = (|S^{d−1}|/M_c) Σ_{dense} f̃(ω) + (|S^{d−1}|/M) Σ_{certified} (f − f̃)(ω),
/// two independent stratified sets; it is unbiased, and f − f̃ = 0 wherever the first samples
/// already bound the cell, so the error is that of the cheap dense set (M_c = 16 M by default).
/// Needle-shaped cells (R ≫ the spacing) put most of V in a small solid angle, which is why many
/// cheap directions pay.
///
/// ρ(ω) is exact: t = min(R, min over the first samples q of |q−p|²/(2ω·(q−p)) for ω·(q−p) > 0);
/// then the nearest sample q of y = p + tω is looked up; if q is not closer to y than p, the
/// segment [p, y] lies in the (convex) cell and ρ ≥ t, so t is the exit; otherwise y lies beyond
/// q's bisector, which cuts the ray earlier: t ← |q−p|²/(2ω·(q−p)) and repeat (t decreases
/// strictly, so this ends). Cost per point: M × (one or a few queries + the first clips), whatever
/// the number of samples within 2R.
///
/// Directions (stratified, each marginally uniform on S^{d−1}, so the estimate is unbiased): a
/// fixed set under a uniformly random rotation per point and per set — d = 2, M equally spaced
/// angles; d = 3, the spherical Fibonacci lattice; d >= 4, Halton points of [0,1]^d mapped by the
/// normal inverse CDF and normalised. Point i's randomness depends on (seed, i) only.
/// Copies (bit-identical rows) are one site: each receives 1/k of its matrix, as in compute_vcm.
///
/// @param[in] points         #P by d, d >= 2, #P >= 1, finite
/// @param[in] offset_radius  R > 0
/// @param[in] options        M, M_c, first clips, seed, threads, progress
/// @return #P symmetric d×d matrices, entry i for points.row(i); positive semi-definite without
///         the control variate, and with it up to the estimator's error (its correction term is
///         ≤ 0, so a point whose first clips miss many neighbours can come out indefinite)
/// @throws std::invalid_argument naming the parameter if #P < 1, d < 2, a coordinate is not
///         finite, R <= 0, M < 1, M_c < −1 or neighbor_count < 0
/// \see monte_carlo_vcm (Fig. 3), compute_vcm (exact, 3D), planar_vcm (exact, 2D)
[[nodiscard]] CovarianceListNd ray_vcm(const PointsNd& points, double offset_radius,
                                       const RayVcmOptions& options = {});

}  // namespace vcm
