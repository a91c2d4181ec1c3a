// src/pipeline/estimate_stages.h — what estimate.cpp and estimate_any_dimension.cpp share
// (internal): the checks of the points, the derived radii of the exact 3D pipeline, the
// Monte-Carlo and any-dimension paths.
#pragma once

#include "pipeline/report.h"
#include "vcm/pipeline/estimate.h"

#include "vcm/estimate/default_radii.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vcm::detail {

/// The radii the exact 3D pipeline uses and why ("" = given).
struct Radii {
  double offset_radius = 0.0, convolution_radius = 0.0;
  std::string offset_origin = "given", convolution_origin = "given";
};

/// The samples a derived B(p, r) holds (default_radii.h).
constexpr int kDefaultBallCount = 50;

/// Given radii, or r from `suggest` (suggest_radii() of the cloud in input order, called only
/// when a radius is to be derived) and R = min(r, the radius of ~50 samples) (2 r with --robust),
/// each derivation reported.
[[nodiscard]] Radii exact_radii(const EstimateOptions& options, const Report& report,
                                const std::function<SuggestedRadii()>& suggest);

/// What the exact 3D pipeline takes from the whole cloud rather than from the points it runs on,
/// so that a tile's run (tiles.cpp) gives its own points the whole run's values.
struct CloudContext {
  Radii radii;
  Eigen::Vector3d orientation_centre = Eigen::Vector3d::Zero();  //!< the normals' sign rule (analyze.h)
  std::optional<int> typical_ball_count;  //!< of the height fit (height_fit_curvature.h); empty with Knn
  std::vector<std::string> warnings;      //!< sparse balls
};

/// The context from what a pass over the cloud gives: the radii, the centroid, and the number of
/// samples within r of each probe (default_radii.h: probe_rows; empty with Kernel::Knn), whose
/// median is the fit's typical ball count and whose mean below 15 gives the sparse-ball warning.
[[nodiscard]] CloudContext cloud_context(const Radii& radii, const Eigen::Vector3d& centroid,
                                         const std::vector<int>& probe_ball_counts, const EstimateOptions& options,
                                         const Report& report);

/// The same from the cloud in memory (input order), the radii reported.
[[nodiscard]] CloudContext cloud_context(const Points& input_points, const EstimateOptions& options, const Report& report);

/// A cloud in Morton order: points.row(rank[i]) is input row i.
struct SpatialCopy {
  Points points;
  std::vector<std::uint32_t> rank;
};
[[nodiscard]] SpatialCopy spatial_copy(const Points& points);

/// The exact 3D pipeline (or the δ-VCM) on `points` in spatial order, gathered into input order.
[[nodiscard]] Estimates estimate_sorted(const EstimateOptions& options, const CloudContext& context, const Points& points,
                                        const std::vector<std::uint32_t>& rank, const Report& report);

/// The warnings when most points are edges or open border (radii that do not fit the cloud).
void warn_if_mostly_features(Estimates& estimates, const Report& report);

/// The sparse-ball warning (docs/method.md, "Warnings") from the samples within r of the probes
/// (default_radii.h: probe_rows): their mean below 15. Nothing with Kernel::Knn or no probes.
void warn_if_sparse(const std::vector<int>& probe_ball_counts, double convolution_radius, Kernel kernel,
                    const Report& report, std::vector<std::string>& warnings);

/// The same from the shares of edge and open-border points (0 to 1), the warnings appended.
void warn_if_mostly_features(double edge_share, double boundary_share, std::vector<std::string>& warnings,
                             const Report& report);

/// A tile's points (owned rows first, then the halo) made a cloud the pipeline accepts: fewer
/// than 4 get far-away companions, beyond the halo, whose estimates are dropped.
void pad_small_tile(Points& points, Eigen::Index own_count, double halo);

/// A point is in a tile's halo when its distance to the tile is at most the halo width times
/// (1 + kHaloMargin): the margin covers the rounding of the distances the stages compare.
constexpr double kHaloMargin = 1e-9;

/// halo_width()'s formula for these options and radii, as the log prints it ("3.5 r + max(2 R, 1.5 r)").
[[nodiscard]] std::string halo_formula(const EstimateOptions& options, double offset_radius, double convolution_radius);

/// estimate() with options.tile_points below the point count (tiles.cpp).
[[nodiscard]] Estimates estimate_tiled(const Points& points, const EstimateOptions& options);

/// A number as the CLI's messages print it ("%g").
[[nodiscard]] std::string number_text(double value);

/// At least 4 rows, all finite; std::invalid_argument naming the row otherwise.
void check_points(const Eigen::Ref<const PointsNd>& points);

/// "ball", "hat" or "knn"; "exact", "monte-carlo" or "monte-carlo-paper": as the CLI spells them.
[[nodiscard]] const char* kernel_name(Kernel kernel);
[[nodiscard]] const char* method_name(VcmMethod method);

/// estimate() with a Monte-Carlo method (D = 3), or for D = 2 or D > 3. Options validated, points
/// checked.
[[nodiscard]] Estimates estimate_monte_carlo(const PointsNd& points, const EstimateOptions& options);

}  // namespace vcm::detail
