// include/vcm/estimate/features.h — sharp edges, corners and open borders from the convolved VCM
// (paper §7.1.1, §7.2, §7.2.1). The rules and their derivations are in docs/method.md,
// "Sharp edges, corners and open borders".
#pragma once

#include "vcm/covariance/convolve.h"
#include "vcm/estimate/analyze.h"
#include "vcm/types.h"

#include <numbers>

namespace vcm {

/// §7.2.1 exact: the edge score r(p) = l2/(l1+l2+l3) at a point of a crease of external angle α
/// (radians, 0 < α ≤ π) in the limit r/R → 0 (Proposition 7.1, Lemma 7.2):
///   r(α) = ½ (α − sin α)/α.
/// The paper's small-angle form r ≈ α²/12 (α ≥ 2√3 T^½) is the leading term of
/// r = α²/12 − α⁴/240 + …: it overestimates r by 0.15% at 10°, 1.4% at 30°, 5.6% at 60°,
/// 13% at 90° and 64% at 180° (where r = ½ exactly).
/// Finite r/R only raises the score at the crease (the faces add (4π/3)(r/R) sin²(α/2) to the
/// numerator and (4π/3)(r/R) to the denominator, docs/method.md), so T = r(α) detects every crease
/// of angle ≥ α at its line.
/// @throws std::invalid_argument unless 0 < α ≤ π
[[nodiscard]] double threshold_for_angle(double external_angle);

/// The inverse of threshold_for_angle on (0, ½]: the external angle α (radians) with r(α) = T;
/// T ≥ ½ gives π. @throws std::invalid_argument unless T > 0
[[nodiscard]] double angle_for_threshold(double threshold);

/// §7.1.1: l3/(l1+l2+l3) of the VCM of a corner whose normal cone is the circular cone of full
/// opening angle α (half-angle β = α/2): (1 − cos β)(2 + cos β)/6 (docs/method.md). A cube corner
/// (normal cone = an octant) gives (π/30 − 1/15)/(π/10) = 0.1211, the cone with β = 41.4°.
/// @throws std::invalid_argument unless 0 < α ≤ π
[[nodiscard]] double corner_threshold_for_angle(double external_angle);

/// The edge threshold on the cell-axis measure (FeatureMeasure::CellAxes) for creases of external
/// angle ≥ α: at a point of B(p, r) ∩ S whose ball holds a fraction f of the far face, the axes'
/// covariance is (1 − f) u₋u₋ᵀ + f u₊u₊ᵀ, whose middle share is ½(1 − √(1 − 4f(1 − f) sin²α));
/// f = 0.1955 is the fraction at distance r/2 from the crease line (the disc beyond a chord at
/// half its radius), so every point within r/2 of a crease of angle ≥ α scores at least this.
/// 30° gives 0.0410. @throws std::invalid_argument unless 0 < α ≤ π
[[nodiscard]] double axis_threshold_for_angle(double external_angle);

/// The corner threshold on the cell-axis measure: l3/(l1+l2+l3) of a cone of normals of half-angle
/// α/2 spread evenly around its axis, ½ sin²(α/2) (30°: 0.0335). The weakest corner whose creases
/// all have angle ≥ α has at least this spread. @throws std::invalid_argument unless 0 < α ≤ π
[[nodiscard]] double axis_corner_threshold_for_angle(double external_angle);

/// Which matrix the sharp-feature tests read (docs/method.md, "Sharp edges, corners and open
/// borders").
enum class FeatureMeasure {
  /// The convolved VCM itself (§7.2), for R well above r, where Proposition 7.1 holds: the
  /// cells of the crease's samples are wedges of radius R and dominate.
  VoronoiCovariance,
  /// The convolved rank-one parts λ₁(V(q)) m_q m_qᵀ of the cells (m_q the axis of q's own cell),
  /// for R ≤ r, where the faces' cells dominate and each cell's finite cross-section (≈ δ²/R² of
  /// its moment, δ the spacing) would otherwise score like a crease everywhere. Two scales: a
  /// crease's score is the same at r and r/2, a smooth bend's falls by 4 (it grows like κ²r²).
  CellAxes,
};

/// Per-point feature flags, one row per point.
struct Features {
  Eigen::VectorXi edge;      //!< #P: 1 on a sharp edge (a crease, never an open border)
  Eigen::VectorXi corner;    //!< #P: 1 on a corner (wide normal cone, §7.1.1); also an edge unless edges_only
  Eigen::VectorXi boundary;  //!< #P: 1 within r of a sample on an open border of the surface
  Points edge_directions;    //!< #P by 3: e3 (§7.2), unit; see features() for the boundary band
  /// #P: the score `edge` was decided on: l2/(l1+l2+l3) of the VCM, or (l2 − l3)/Σ of the cells'
  /// axes with FeatureMeasure::CellAxes
  Eigen::VectorXd edge_scores;
  Eigen::VectorXi border_samples; //!< #P: 1 for the samples found on an open border
};

/// Options of features(); the defaults live here and nowhere else.
struct FeatureOptions {
  /// T of §7.2: edge where l2/(l1+l2+l3) ≥ T. Default: threshold_for_angle(30°) = 0.02254.
  double threshold = threshold_for_angle(std::numbers::pi / 6);
  /// §7.2.1 edges-only mode: also require l2/l3 ≥ edge_ratio, so that corners (l2 ≈ l3) and
  /// points beside them are left out.
  bool edges_only = false;
  double edge_ratio = 4.0;  //!< edges-only mode: minimum l2/l3 (∞ when l3 = 0)
  /// Corner where l3/(l1+l2+l3) ≥ corner_threshold; 0 = corner_threshold_for_angle(α) with
  /// α = angle_for_threshold(threshold), so one angle drives both tests.
  double corner_threshold = 0.0;
  /// A sample is on an open border when the directions to its neighbours in B(p,r), projected on
  /// its tangent plane (normal e1), leave an empty angle ≥ border_gap (radians). At a border the
  /// empty angle is ≈ π (a hull vertex of the sampled region), at a crease and inside a face it
  /// is small (≈ 2π ln N / N for N neighbours).
  double border_gap = 0.75 * std::numbers::pi;
  Kernel kernel = Kernel::Ball;  //!< the kernel `analysis` was convolved with
  int neighbor_count = 50;       //!< k, for Kernel::Knn only
  FeatureMeasure measure = FeatureMeasure::VoronoiCovariance;  //!< see FeatureMeasure
  /// CellAxes only: the external angle α (radians) that sets its two thresholds
  /// (axis_threshold_for_angle, axis_corner_threshold_for_angle); `threshold` is not used then.
  double min_angle = std::numbers::pi / 6;
  /// CellAxes only: a crease (corner) keeps at least this share of its score at r/2; a smooth bend
  /// keeps about ¼, a crease at distance x < r/4 from p more than 0.7 (docs/method.md).
  double scale_ratio = 0.6;
  int threads = 0;               //!< 0 = all cores; results do not depend on it
};

/// Sharp edges (§7.2 step 2c), corners (§7.1.1) and open borders, per point.
///
/// 1. Border samples: the empty-angle test of FeatureOptions::border_gap (fewer than 3
///    neighbours also counts as a border). `boundary` = 1 for every point within r of one.
/// 2. The VCM is re-convolved without the cells of the border samples (their Voronoi cells open
///    into the plane of the surface, a half-disc of radius R that scores like a crease of angle π).
///    Off the boundary band this is exactly the matrix of `analysis`.
/// 3. On that matrix, with l1 ≥ l2 ≥ l3 and Σ = l1+l2+l3:
///      edge   = l2/Σ ≥ T (and, with edges_only, l2/l3 ≥ edge_ratio),
///      corner = l2/Σ ≥ T and l3/Σ ≥ corner_threshold (a sharp point whose normal cone is wide
///               in both directions; corner_threshold_for_angle(α) < threshold_for_angle(α), so
///               the cone test alone would fire first on smooth curved parts),
///      edge direction = e3.
///    So edge = (analysis.edge_scores ≥ T) everywhere except in the boundary band, and except
///    step 4.
/// With FeatureMeasure::CellAxes, steps 2 and 3 read the convolved cell axes A_r and A_{r/2}
/// instead (the same border handling): with a = (l2 − l3)/Σ (a crease: the isotropic spread of
/// noisy axes cancels in the difference) and c = l3/Σ of A_r, a_h and c_h those of A_{r/2},
///      core   = a ≥ axis_threshold_for_angle(min_angle) and a_h ≥ scale_ratio · a,
///      crease = core, or a ≥ that threshold within 3r/4 of a core point that has at least 3
///               other core points within r/2 (the core is the band within ≈ r/4 of the crease
///               line; this completes it to the band where B(p, r) meets the crease, and leaves
///               isolated noisy core points alone),
///      corner = c ≥ axis_corner_threshold_for_angle(min_angle) and c_h ≥ scale_ratio · c,
///      edge   = crease, or corner unless edges_only; edge direction = e3 of A_r.
/// 4. Both measures: an edge point whose B(p, r) holds edge points of several creases (near a
///    vertex: the sum of their e3 e3ᵀ has a largest-eigenvalue share below 0.85) has an e3 that
///    follows none of them; it is a corner, and no edge with edges_only. With the VCM (R > r) such
///    a point, or a sharp point that edges_only left out (l2/l3 < edge_ratio), first gets a second
///    look at r/2: if the VCM convolved over B(p, r/2) is sharp and no corner at p, and its e3 at
///    the points of B(p, r/2) sharp at r and at r/2 share one axis, the point is an edge with that
///    e3, and no corner (its edge score stays that of r). Knn: the r/2 balls hold max(6, k/4).
/// 5. With the VCM (R > r), along the crease lines: the edge points whose B(p, r) holds one
///    straight crease (the e3 e3ᵀ of its edge points share one axis to 0.99) define lines (the
///    point, its e3). A sharp point (edge, or edge score ≥ T) within 0.2r of the lines of at least
///    10 of them within 2r, lines whose directions share one axis to 0.95, is an edge with that
///    axis as e3, and no corner: near vertices and under noise the crease's direction farther
///    along it is better than the blend that B(p, r) holds, and the edges reach closer to the
///    vertices (Table 2 in docs/experiments.md).
///
/// @param[in] points              #P by 3, the cloud that `vcm` belongs to
/// @param[in] vcm                 #P matrices V(p) from compute_vcm (unconvolved)
/// @param[in] analysis            analyze(points, convolve(points, vcm, r, {kernel ...}))
/// @param[in] convolution_radius  r > 0: the convolution radius, and the radius of the border
///                                test's neighbourhoods and of the boundary band (used by Knn too)
/// @param[in] options             thresholds, mode, kernel, threads
/// @return the per-point Features
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0, T <= 0,
///         edge_ratio < 1, corner_threshold < 0 or border_gap not in (0, 2π]
[[nodiscard]] Features features(const Points& points, const CovarianceList& vcm, const Analysis& analysis,
                                double convolution_radius, const FeatureOptions& options = {});

}  // namespace vcm
