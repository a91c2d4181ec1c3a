// src/estimate/second_order_inversion.h — the second-order inversion of eq. 6.10's eigenvalue
// ratios that curvature() uses (internal; the tests check it on spheres and cylinders).
#pragma once

#include "vcm/covariance/convolve.h"

#include <Eigen/Core>

namespace vcm::detail {

/// The second-order relation between measured ratios m = (l2/l1, l3/l1) and u = (u₁, u₂), where
/// uᵢ = c κᵢ² r² (c = 1/4 ball, 3/20 hat): mᵢ = uᵢ (1 + εᵢ(u)), with
///   ball: εᵢ = (15 uᵢ + 15 uⱼ + 2 √(uᵢuⱼ)) / 24,   hat: εᵢ = (291 uᵢ + 291 uⱼ + 26 √(uᵢuⱼ)) / 504.
/// Returns u solving it (fixed-point iteration, m ≥ 0). Exposed for the tests.
[[nodiscard]] Eigen::Vector2d invert_second_order(const Eigen::Vector2d& measured, Kernel kernel);
}  // namespace vcm::detail
