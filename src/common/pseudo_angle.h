// src/common/pseudo_angle.h — a stand-in for atan2 that orders directions the same way (internal).
//
// In: a direction (x, y) of the plane. Out: a number that increases strictly with atan2(y, x) on
// (−π, π], without trigonometry: sorting or binning directions by it is sorting or binning them
// by angle. Used to order a clipped cell's new face (convex_cell.cpp); the open-border test
// (features.cpp) bins directions by the same t, from comparisons.
#pragma once

#include <cmath>

namespace vcm::detail {

/// In [−2, 2] with atan2's cut: 0 at angle 0, ±1 at ±π/2, 2 at π. Within each quadrant it is
/// tan φ / (1 + tan φ), φ the angle from the quadrant's start. 0 for (0, 0).
inline double pseudo_angle(double y, double x) {
  const double sum = std::abs(x) + std::abs(y);
  if (sum == 0.0) return 0.0;
  const double turn = 1.0 - x / sum;  // 0 at angle 0, 1 at ±π/2, 2 at ±π
  return y < 0.0 ? -turn : turn;
}

}  // namespace vcm::detail
