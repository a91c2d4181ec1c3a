// include/vcm/estimate/height_fit_curvature.h — principal curvatures from a quadric fitted to the
// samples of B(p, r) in the frame of the VCM's normal (docs/method.md, "Principal curvatures").
//
// In: the cloud, its eigen-analysis (the convolved VCM's normal e1 at every point) and r.
// Out: a Curvature (curvature.h) per point. The VCM gives the frame, which it estimates robustly
// (§5), and the fit the second-order term, which eq. 6.10 reads only through κ² r²/4 of an
// eigenvalue ratio, a small number that noise and the cells' finite cross-sections bias.
#pragma once

#include "vcm/covariance/convolve.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/curvature.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/types.h"

#include <optional>
#include <vector>

namespace vcm {

/// Options of height_fit_curvature(); the defaults live here and nowhere else.
struct HeightFitOptions {
  Kernel kernel = Kernel::Ball;  //!< Ball and Hat fit over B(p, r); Knn over the k nearest samples
  int neighbor_count = 50;       //!< k, for Kernel::Knn only
  /// At most this many samples enter one fit: beyond it, a uniform random subset of B(p, r)
  /// chosen by a hash of the samples' coordinates (the same subset whatever the cloud's order or
  /// tiling), which keeps the radius, and so the bias, and bounds the cost on dense clouds.
  int max_fit_points = 512;
  /// The typical number of samples in B(p, r) (see height_fit_curvature()); empty:
  /// typical_ball_count(points, r). A tile (pipeline/tiles.h) passes the whole cloud's.
  std::optional<int> typical_ball_count{};
  int threads = 0;  //!< 0 = all cores; results do not depend on it
};

/// The fit's results: the curvatures, and the normal of the fitted graph at p.
struct HeightFit {
  Curvature curvature;  //!< k1 ≥ k2 ≥ 0, d1, d2, mean_abs_curvature
  /// #P by 3: the unit normal (−h_u t₁ − h_v t₂ + n)/√(1 + |∇h|²) of the fitted graph above p, on
  /// the side of analysis's normal n; n itself where the fit is undetermined. It removes the
  /// O(κr) tilt of an averaged normal where B(p, r) ∩ S is one-sided (open borders) or curved
  /// unevenly, which no covariance of B(p, r) can.
  Points normals;
  /// #P: 1 where the quadric fit gave the point's values, 0 where `fallback`'s curvature and
  /// analysis's normal stay (too few samples, or a degenerate fit).
  Eigen::VectorXi fitted;
};

/// At each point p, with the frame (t₁, t₂, n) of analysis (n = e1, t₁ = e2, t₂ = e3), the
/// least-squares height function h(u, v) = c + a₁u + a₂v + ½(A u² + 2B uv + C v²) of the samples
/// q of B(p, r) (u, v, h the coordinates of q − p in that frame); the principal curvatures are
/// the generalised eigenvalues of the graph's second fundamental form Hess h/√(1 + |∇h|²) against
/// its first fundamental form I + ∇h∇hᵀ at (0, 0), the principal directions their eigenvectors
/// lifted onto the graph. Magnitudes k1 ≥ k2 ≥ 0 are reported, as the VCM estimator does; d1 is
/// projected on the plane of n, d2 = n × d1.
/// Where B(p, r) holds fewer samples than the typical ball, the fit takes that many nearest
/// samples instead, those within 2r, as at an open border, where a one-sided ball would double
/// the gradient's variance. Fewer than 6 samples or a singular fit (collinear samples) give the eigenvalue-ratio value of
/// `fallback` for that point (the caller passes curvature()'s result, or zeros).
///
/// @param[in] points              #P by 3
/// @param[in] analysis            analyze(points, convolve(points, vcm, r, ...)): the frames
/// @param[in] convolution_radius  r > 0, the radius of the fit (ignored by Kernel::Knn)
/// @param[in] fallback            #P rows, used where the fit is not determined
/// @param[in] options             kernel, subsampling, threads
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0 (Ball, Hat),
///         k < 6 (Knn) or max_fit_points < 6
/// The median number of samples in B(p, radius) over the rows probe_rows() gives
/// (default_radii.h: up to 1000 evenly spaced; deterministic, a function of the cloud's order).
[[nodiscard]] int typical_ball_count(const Points& points, double radius);

/// The number of samples of `tree` within `radius` of each probe row of `points`
/// (default_radii.h: probe_rows), whose median typical_ball_count() takes.
[[nodiscard]] std::vector<int> probe_ball_counts(const KdTree& tree, const Points& points, double radius);

/// The median of the probes' ball counts, as typical_ball_count() takes it (0 for none).
[[nodiscard]] int median_ball_count(std::vector<int> counts);

[[nodiscard]] HeightFit height_fit_curvature(const Points& points, const Analysis& analysis, double convolution_radius,
                                             const Curvature& fallback, const HeightFitOptions& options = {});

}  // namespace vcm
