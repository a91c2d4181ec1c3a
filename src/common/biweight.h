// src/common/biweight.h — Tukey's biweight from residuals, shared by the robust fits of
// src/estimate (height_fit_curvature, crease_normals).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace vcm::detail {

/// Tukey's constant: 95% efficiency on Gaussian residuals, zero weight beyond 4.685 scales.
inline constexpr double kBiweight = 4.685;

/// weights[k] = (1 − t²)² for t = |residuals[k]| / (kBiweight · s) < 1, else 0, where s = 1.4826 ×
/// the median |residual| (the MAD's Gaussian scale). Returns false, weights unspecified, when
/// s ≤ `exact` (an exact fit: nothing to reweight).
inline bool biweights(const std::vector<double>& residuals, double exact, std::vector<double>& weights) {
  weights.assign(residuals.begin(), residuals.end());
  for (double& w : weights) w = w < 0.0 ? -w : w;
  const auto middle = weights.begin() + static_cast<std::ptrdiff_t>(weights.size() / 2);
  std::nth_element(weights.begin(), middle, weights.end());
  const double spread = 1.4826 * *middle;
  if (!(spread > exact)) return false;
  for (std::size_t k = 0; k < residuals.size(); ++k) {
    const double t = (residuals[k] < 0.0 ? -residuals[k] : residuals[k]) / (kBiweight * spread);
    weights[k] = t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0;
  }
  return true;
}

}  // namespace vcm::detail
