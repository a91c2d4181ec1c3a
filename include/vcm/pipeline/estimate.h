// include/vcm/pipeline/estimate.h — the whole `vcm estimate` job in one call.
//
//   points → V(p) (eq. 2.1; exact, δ-VCM or Monte-Carlo) → convolution (eq. 2.2)
//          → eigen-analysis (§6, §7.2) → normals and curvatures (a quadric fit or eq. 6.10)
//          → sharp edges, corners, open borders (§7) → Estimates, one row per input point.
//
// In: a cloud (#P by 3, or #P by D for D = 2 and D > 3) and EstimateOptions, whose fields are
// named as the CLI's options; a field left empty (std::nullopt) is derived from the data as the
// CLI derives it, and Estimates says which value was used and why. Out: named per-point arrays in
// input order. estimate_columns() and estimate_table() turn them into the CLI's output columns
// (docs/conventions.md), bit for bit what `vcm estimate` writes for the same cloud and options.
//
//   vcm::Estimates e = vcm::estimate(points, {.convolution_radius = 0.1});
//   e.normals(i, 0..2), e.principal_curvatures(i, 0..1), e.edge[i], e.offset_radius
#pragma once

#include "vcm/covariance/convolve.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/montecarlo/points_nd.h"
#include "vcm/types.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vcm {

/// How V(p) of eq. 2.1 is computed (the CLI's --method).
enum class VcmMethod {
  Exact,            //!< the exact cell ∩ ball integrals (D = 2, 3)
  MonteCarlo,       //!< certified rays with a control variate (ray_vcm.h), any D
  MonteCarloPaper,  //!< the paper's Fig. 3 sampler (monte_carlo_vcm.h), any D
};

/// Which estimator gives k1 k2 d1 d2 (the CLI's --curvature).
enum class CurvatureEstimator {
  Auto,  //!< Fit where R ≤ r (the default radii), EigenvalueRatios where R > r
  Fit,   //!< a Tukey-reweighted quadric over B(p, r) in the VCM's frame (height_fit_curvature.h)
  EigenvalueRatios,  //!< eq. 6.10 on the convolved VCM (curvature.h)
};

/// Progress of one stage ("voronoi cells", "convolution", ...): `done` of `total` items. Called
/// from the calling thread only. An exception thrown from it stops the run and propagates out of
/// estimate() (the Python module raises KeyboardInterrupt this way).
using StageProgress = std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

/// One line of the run's report (the derived radii and why, thresholds, stage times, warnings),
/// without a trailing newline; the CLI prints each as "[vcm] <line>" on stderr.
using LogCallback = std::function<void(std::string_view line)>;

/// Options of estimate(); named as the CLI's options (`vcm estimate --help`), defaults as there.
struct EstimateOptions {
  /// R of eq. 2.1 (-R). Empty: min(r, the radius whose balls hold ~50 samples); 2 r with
  /// robust_neighbors; 10 r with a Monte-Carlo method or D ≠ 3 (docs/method.md, "Default radii").
  std::optional<double> offset_radius;
  /// r of eq. 2.2 (-r). Empty: B(p, r) holds about 50 points (suggest_radii).
  std::optional<double> convolution_radius;
  Kernel kernel = Kernel::Ball;  //!< --kernel
  int neighbor_count = 50;       //!< -k: the samples Kernel::Knn sums
  /// --robust K: the δ-VCM with the distance to the measure of the K nearest samples (K ≥ 2).
  std::optional<int> robust_neighbors;
  CurvatureEstimator curvature = CurvatureEstimator::Auto;  //!< --curvature
  /// --threshold T on l2/(l1+l2+l3) (§7.2). Empty: threshold_for_angle(min_angle).
  std::optional<double> threshold;
  double min_angle = 30.0;   //!< --min-angle: smallest external crease angle to detect, degrees
  bool edges_only = false;   //!< --edges-only: sharp edges without the corners (§7.2.1)
  bool normals_only = false; //!< --normals-only: stop after the eigen-analysis and the normals' fit
  bool raw_vcm = false;      //!< --raw-vcm: also return V(p) itself (3D only)
  VcmMethod method = VcmMethod::Exact;  //!< --method
  /// --samples: rays per point (MonteCarlo, empty = 256) or steps (MonteCarloPaper, empty = 1000 #P)
  std::optional<std::int64_t> samples;
  std::uint64_t seed = 1;  //!< --seed of the Monte-Carlo methods (same output for any thread count)
  int threads = 0;         //!< -j: worker threads, 0 = all cores; results do not depend on it
  /// --tile-points N: below the point count, the cloud is processed in tiles of at most N own
  /// points, each with the halo its estimates need (pipeline/tiles.h, docs/method.md "Tiles"):
  /// the same estimates (up to summation order) in less memory. Exact method in 3D, no --robust.
  std::optional<std::size_t> tile_points;
  StageProgress progress;  //!< null: silent
  LogCallback log;         //!< null: silent
};

/// What estimate() computed. Every array has one row per input point, in input order; an array
/// that the options did not ask for has 0 rows (normals_only: no curvatures, no features; D ≠ 3:
/// see each field). Unit vectors are unoriented in the VCM; normals are oriented away from the
/// cloud's centroid, edge_directions so that (normal, d, edge direction) is right-handed.
struct Estimates {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  int dimension = 3;  //!< D of the cloud

  double offset_radius = 0.0;       //!< R used, in the cloud's units
  double convolution_radius = 0.0;  //!< r used, in the cloud's units
  std::string offset_radius_origin;       //!< "given" or how it was derived ("min(r, radius of ~50 samples)", ...)
  std::string convolution_radius_origin;  //!< "given" or "B(p,r) holds ~50 points"

  /// #P by D: the unit normal. 3D exact: the normal of the quadric fitted over B(p, r) in the
  /// VCM's frame (edge points: a robust plane of their own face); otherwise e1 of V∗χ_r (§6).
  Matrix normals;
  /// #P by D: l1 ≥ l2 ≥ … of the convolved VCM V∗χ_r(p) (eq. 2.2), units of length^(D+2).
  Matrix eigenvalues;
  Eigen::VectorXd edge_scores;  //!< #P: l2/(l1+…+lD) (§7.2 step 2c), dimensionless

  /// #P by 2 in 3D: k1 ≥ k2 ≥ 0, the principal curvature magnitudes (1/length; eq. 6.10 or the
  /// fit); #P by 1 in 2D: |κ| of the curve. 0 rows with normals_only or D > 3.
  Matrix principal_curvatures;
  /// #P by 6 (3D): the unit principal directions d1 (of k1) then d2 = n × d1.
  Matrix principal_directions;
  Eigen::VectorXd mean_abs_curvature;  //!< #P (3D): k1 + k2 (Fig. 9)

  Eigen::VectorXi edge;      //!< #P (3D): 1 on a sharp crease (§7.2), never on an open border
  Matrix edge_directions;    //!< #P by 3 (3D): e3, the direction of the crease (§7.2), unit
  Eigen::VectorXi corner;    //!< #P (3D, 2D): 1 on a corner (§7.1.1, Lemma 7.2 in 2D)
  Eigen::VectorXi boundary;  //!< #P (3D): 1 within r of a sample on an open border

  /// #P by 6 with raw_vcm (3D): the unconvolved V(p) of eq. 2.1, vxx vxy vxz vyy vyz vzz.
  Matrix raw_vcm;

  std::vector<std::string> warnings;  //!< radii that do not fit the cloud (also sent to log)
};

/// Runs the pipeline of `vcm estimate` on a 3D cloud.
///
/// @param[in] points   #P by 3, #P ≥ 4, finite
/// @param[in] options  see EstimateOptions
/// @throws std::invalid_argument with the CLI's message, naming the option ("--offset-radius:
///         must be a positive number, got -1") or the points ("points: 3 points, at least 4 are
///         needed", "points: row 7: coordinate is not finite (nan)")
[[nodiscard]] Estimates estimate(const Points& points, const EstimateOptions& options = {});

/// The same for a cloud of any dimension D ≥ 2 (#P by D): D = 3 is estimate(Points); D = 2 the
/// planar VCM (exact or Monte-Carlo); D > 3 a Monte-Carlo method (method must not be Exact).
[[nodiscard]] Estimates estimate(const PointsNd& points, const EstimateOptions& options);

/// The CLI's output columns for `estimates` (docs/conventions.md), in order:
///   3D: x y z nx ny nz l1 l2 l3 edge_score [k1 k2 d1x … d2z mean_abs_curvature edge ex ey ez
///       corner boundary] [vxx vxy vxz vyy vyz vzz]
///   2D: x y nx ny l1 l2 k edge_score corner;  D > 3: x0.. n0.. l1..lD edge_score
[[nodiscard]] std::vector<OutputColumn> estimate_columns(const Estimates& estimates);

/// #P by estimate_columns().size(): the positions, then the estimates, row i for points.row(i).
[[nodiscard]] Eigen::MatrixXd estimate_table(const Eigen::Ref<const PointsNd>& points, const Estimates& estimates);

/// The same table from estimates that are no longer needed: each array is freed once copied, so
/// that the peak holds the table and one array (the CLI's write: ~230 rather than ~420 bytes a
/// point). `estimates` is left with empty arrays.
[[nodiscard]] Eigen::MatrixXd estimate_table(const Eigen::Ref<const PointsNd>& points, Estimates&& estimates);

/// Parses an option value as the CLI spells it, or throws std::invalid_argument with the CLI's
/// message ("--kernel: foo not in {ball,hat,knn}").
[[nodiscard]] Kernel parse_kernel(std::string_view name);
[[nodiscard]] VcmMethod parse_method(std::string_view name);
[[nodiscard]] CurvatureEstimator parse_curvature(std::string_view name);

/// Throws std::invalid_argument with the CLI's message for the first option out of its range or
/// not available in `dimension` (2 ≤ D ≤ 16; Monte-Carlo only above 3, --raw-vcm and
/// --edges-only in 3D only, ...). estimate() calls it first.
void validate(const EstimateOptions& options, int dimension = 3);

}  // namespace vcm
