// src/pipeline/estimate_stages.h — what estimate.cpp and estimate_any_dimension.cpp share
// (internal): the checks of the points, the derived radii of the exact 3D pipeline, the
// Monte-Carlo and any-dimension paths.
#pragma once

#include "pipeline/report.h"
#include "vcm/pipeline/estimate.h"

#include <string>

namespace vcm::detail {

/// The radii the exact 3D pipeline uses and why ("" = given).
struct Radii {
  double offset_radius = 0.0, convolution_radius = 0.0;
  std::string offset_origin = "given", convolution_origin = "given";
};

/// Given radii, or r from suggest_radii and R = min(r, the radius of ~50 samples) (2 r with
/// --robust), each derivation reported. `points` in input order (suggest_radii samples by stride).
[[nodiscard]] Radii exact_radii(const Points& points, const EstimateOptions& options, const Report& report);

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
