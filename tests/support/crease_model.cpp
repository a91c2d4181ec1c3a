// tests/support/crease_model.cpp — see crease_model.h.
#include "support/crease_model.h"

#include <algorithm>
#include <cmath>

namespace vcm::testing {

double crease_edge_score(double external_angle, double distance_ratio, double radius_ratio) {
  const double alpha = external_angle, R = 1.0, r = radius_ratio, d = distance_ratio * r;
  const double half_sin = std::sin(alpha / 2), half_cos = std::cos(alpha / 2), cot = half_cos / half_sin;
  // 2×2 matrix in the plane of the normals: e1 = bisector, e2 = across the crease towards p's face.
  double m11 = 0.0, m12 = 0.0, m22 = 0.0;
  if (d < r) {
    const double length = 2.0 * std::sqrt(r * r - d * d);
    m11 += R * R * R * R / 8.0 * (alpha + std::sin(alpha)) * length;
    m22 += R * R * R * R / 8.0 * (alpha - std::sin(alpha)) * length;
  }
  auto needle = [&](double a) {
    const double l = std::min(R, a * cot);
    return (R * R * R + l * l * l) / 3.0;
  };
  // Midpoint rule across the crease; the chord length along y is exact.
  const int steps = 4000;
  double own = 0.0, other = 0.0;
  const double low = std::max(0.0, d - r), high = d + r;
  for (int k = 0; k < steps; ++k) {
    const double a = low + (k + 0.5) * (high - low) / steps;
    const double y2 = r * r - (a - d) * (a - d);
    if (y2 > 0.0) own += needle(a) * 2.0 * std::sqrt(y2) * (high - low) / steps;
    const double b = (k + 0.5) * r / steps;
    const double z2 = r * r - (d * d + b * b + 2.0 * d * b * std::cos(alpha));
    if (z2 > 0.0) other += needle(b) * 2.0 * std::sqrt(z2) * r / steps;
  }
  // Face normals (cos α/2, ±sin α/2) in (e1, e2).
  m11 += (own + other) * half_cos * half_cos;
  m22 += (own + other) * half_sin * half_sin;
  m12 += (own - other) * half_cos * half_sin;
  const double trace = m11 + m22, det = m11 * m22 - m12 * m12;
  const double l1 = 0.5 * trace + std::sqrt(std::max(0.0, 0.25 * trace * trace - det));
  return (trace - l1) / trace;
}

}  // namespace vcm::testing
