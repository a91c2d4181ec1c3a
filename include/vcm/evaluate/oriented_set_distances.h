// include/vcm/evaluate/oriented_set_distances.h — the paper's distances between oriented sets
// (§7.3.1): a finite point set whose every point carries a tangent direction.
#pragma once

#include "vcm/types.h"

#include <cstddef>
#include <limits>

namespace vcm {

/// The value of a figure that could not be measured (an empty set, a zero denominator).
inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

/// A finite oriented set: positions and a direction per point (any length, any sign).
struct OrientedSet {
  Points positions;   //!< #S by 3
  Points directions;  //!< #S by 3; a direction's sign and length do not matter
};

/// δ∞, δ₁ and α₁ from one oriented set C to another C′ (paper §7.3.1). NaN when C or C′ is empty.
struct OrientedSetDistances {
  std::size_t from_count = 0;  //!< #C
  std::size_t to_count = 0;    //!< #C′
  double half_hausdorff = kUnset;      //!< δ∞(C, C′) = max over p ∈ C of d(p, C′)
  double mean_distance = kUnset;       //!< δ₁(C, C′) = mean over p ∈ C of d(p, C′)
  double mean_angle_degrees = kUnset;  //!< α₁(C, C′) = mean over p ∈ C of ∠(t(p), t(p′)), p′ = nn_C′(p)
};

/// The unoriented angle between two directions (lines), in degrees, in [0, 90]:
/// atan2(|a × b|, |a · b|), accurate near 0 and 90. NaN if either is zero or not finite.
[[nodiscard]] double line_angle_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Distances from `from` to `to` (swap the arguments for the primed ones δ′∞, δ′₁). The nearest
/// neighbour p′ is found with a kd-tree (ties: any of them); angles are line_angle_degrees, so
/// directions are unoriented, as a sharp edge's tangent has no sign. Points of `from` with a
/// non-finite direction are left out of α₁ (not of δ∞, δ₁).
///
/// @param[in] from  C, any size
/// @param[in] to    C′, any size
/// @return the three figures; NaN when either set is empty
[[nodiscard]] OrientedSetDistances oriented_set_distances(const OrientedSet& from, const OrientedSet& to);

}  // namespace vcm
