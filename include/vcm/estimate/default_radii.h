// include/vcm/estimate/default_radii.h — radii derived from the data when the user gives none.
#pragma once

#include "vcm/types.h"

namespace vcm {

/// Radii suggested by suggest_radii().
struct SuggestedRadii {
  double convolution_radius = 0.0;  //!< r
  double offset_radius = 0.0;       //!< R
};

/// The paper's guidance (§7.2.1): r such that B(p, r) holds about `neighbor_count` points — the
/// median, over up to 1000 evenly spaced points, of the distance to the neighbor_count-th nearest
/// neighbour (the point itself counted) — and R = offset_factor · r. R must stay below the
/// one-sided reach of the surface (§7.2.1) and well above r for Proposition 7.1's O(r/R) term to
/// be small; 10 balances both on scans and CAD parts. Deterministic (no randomness).
///
/// @param[in] points          #P by 3, #P >= 2
/// @param[in] neighbor_count  target number of points per convolution ball (default 50)
/// @param[in] offset_factor   R / r (default 10)
/// @return r and R, both > 0
/// @throws std::invalid_argument if the cloud has fewer than 2 distinct points
[[nodiscard]] SuggestedRadii suggest_radii(const Points& points, int neighbor_count = 50,
                                           double offset_factor = 10.0);

}  // namespace vcm
