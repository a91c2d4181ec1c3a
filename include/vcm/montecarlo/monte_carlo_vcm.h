// include/vcm/montecarlo/monte_carlo_vcm.h — the paper's Monte-Carlo VCM (§3.1, Fig. 3), any d.
//
// In: a cloud C (#P by d), an offset radius R, a number of steps N and a seed. Out: one d×d matrix
// per point, V(p) of eq. 2.1 (the same quantity as compute_vcm in 3D), plus Fig. 3's own output
// C(p)/M and the constant between them. Only nearest-neighbour and radius-count queries are used.
#pragma once

#include "vcm/montecarlo/points_nd.h"
#include "vcm/types.h"

#include <cstdint>

namespace vcm {

/// Options of monte_carlo_vcm(); the defaults live here and nowhere else.
struct MonteCarloVcmOptions {
  std::int64_t sample_count = 0;  //!< N, the number of steps of Fig. 3; 0 = 1000 × #P
  std::uint64_t seed = 1;         //!< step i draws from a generator seeded by (seed, i) only
  int threads = 0;                //!< 0 = all cores; the result is bit-identical for every count
  ProgressCallback progress = nullptr;  //!< called from the calling thread only
};

/// What monte_carlo_vcm() returns: Fig. 3's output and V(p).
struct MonteCarloVcm {
  CovarianceListNd vcm;           //!< #P: estimates of V(p) = ∫_{Vor(p) ∩ B(p,R)} (x−p)(x−p)ᵀ dx
  CovarianceListNd paper_output;  //!< #P: Fig. 3 step 3, C(p)/M (→ V(p)/|C^R| as N → ∞)
  double total_weight = 0.0;      //!< M = Σ 1/k over the N steps
  double offset_volume = 0.0;     //!< |C^R| estimated as M·#P·ω_d R^d / N: vcm = paper_output × this
};

/// Fig. 3 of the paper, N steps: each picks a uniformly random row p of C and a uniform x in
/// B(p,R), counts k = |C ∩ B(x,R)|, finds the nearest sample p′ of x and adds (1/k)(x−p′)(x−p′)ᵀ
/// to C(p′) and 1/k to M; finally C(p) ← C(p)/M.
///
/// The constant (docs/method.md, "Monte-Carlo VCM"): x has density k(x)/(#P ω_d R^d) on the
/// offset C^R, so each step adds to C(p′) a quantity of expectation V(p′)/(#P ω_d R^d) and to M
/// one of expectation |C^R|/(#P ω_d R^d). Hence C(p)/M → V(p)/|C^R|, and
///   V(p) ≈ C(p)·#P·ω_d R^d / N = (C(p)/M)·(M·#P·ω_d R^d / N),
/// which is `vcm`; it is unbiased for every N. Its relative error at one point falls like
/// 1/√(N_p), N_p ≈ N/#P the number of steps that land in that point's cell.
///
/// Parallel: steps run in chunks; each step's draws come from a counter-based generator keyed
/// by (seed, step), and the chunk's contributions are added in step order, so the output does
/// not depend on the thread count. Copies (bit-identical rows) are one site: each receives 1/k
/// of the site's matrix, as in compute_vcm.
///
/// @param[in] points         #P by d, d >= 2, #P >= 1, finite
/// @param[in] offset_radius  R > 0
/// @param[in] options        N, seed, threads, progress
/// @return vcm, paper_output (#P each), M and the estimated |C^R|
/// @throws std::invalid_argument naming the parameter if #P < 1, d < 2, a coordinate is not
///         finite, R <= 0 or N < 0
/// \see ray_vcm (the variance-reduced estimator), compute_vcm (exact, 3D)
[[nodiscard]] MonteCarloVcm monte_carlo_vcm(const PointsNd& points, double offset_radius,
                                            const MonteCarloVcmOptions& options = {});

}  // namespace vcm
