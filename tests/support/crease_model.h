// tests/support/crease_model.h — the first-order edge score of a straight crease off its line
// (Proposition 7.1 and Lemma 7.2 for the crease cells, needles for the faces; docs/method.md).
#pragma once

namespace vcm::testing {

/// l2/(l1+l2+l3) of the continuous VCM of two half-planes meeting at external angle α, summed
/// over B(p, r) ∩ S (ball kernel) for p on one face at in-face distance d from the crease:
/// - crease: Lemma 7.2's R⁴/8 (α ± sin α) per unit length, times the crease length 2√(r² − d²),
///   along the bisector e1 and the direction e2 across the crease;
/// - faces: each face point q at in-face distance a from the crease carries the needle
///   ∫_{−ℓ}^{R} t² dt n nᵀ = (R³ + ℓ³)/3 n nᵀ, ℓ = min(R, a cot(α/2)) being where the concave-side
///   needle meets the bisector plane; a point at distance b on the other face is in B(p, r) when
///   d² + b² + 2 d b cos α + y² ≤ r² (y along the crease).
/// O(r/R) terms are kept; sampling (cell cross-sections) is not modelled.
/// @param external_angle  α in radians, (0, π)
/// @param distance_ratio  d / r ≥ 0
/// @param radius_ratio    r / R > 0
double crease_edge_score(double external_angle, double distance_ratio, double radius_ratio);

}  // namespace vcm::testing
