// include/vcm/estimate/default_radii.h — radii derived from the data when the user gives none.
#pragma once

#include "vcm/spatial/kd_tree.h"
#include "vcm/types.h"

#include <vector>

namespace vcm {

/// Radii suggested by suggest_radii().
struct SuggestedRadii {
  double convolution_radius = 0.0;  //!< r
  double offset_radius = 0.0;       //!< R
};

/// The paper's guidance (§7.2.1): r such that B(p, r) holds about `neighbor_count` points — the
/// median, over up to 1000 evenly spaced points, of the distance to the neighbor_count-th nearest
/// neighbour (the point itself counted) — and R = offset_factor · r. `vcm estimate` uses the r
/// and, as its default R, min(r_user, that r) (docs/method.md, "Default radii"); offset_factor
/// serves the callers that want the paper's large-R regime. Deterministic (no randomness).
///
/// @param[in] points          #P by 3, #P >= 2
/// @param[in] neighbor_count  target number of points per convolution ball (default 50)
/// @param[in] offset_factor   R / r (default 10)
/// @return r and R, both > 0
/// @throws std::invalid_argument if the cloud has fewer than 2 distinct points
[[nodiscard]] SuggestedRadii suggest_radii(const Points& points, int neighbor_count = 50,
                                           double offset_factor = 10.0);

/// The rows that suggest_radii() and typical_ball_count() probe: min(1000, #P) rows evenly
/// spaced in input order, row k·#P/probes for k = 0, 1, ... (a cloud read in chunks takes the
/// same rows, include/vcm/pipeline/estimate_file.h).
[[nodiscard]] std::vector<Eigen::Index> probe_rows(Eigen::Index point_count);

/// The distance from each probe row of `points` to its neighbor_count-th nearest sample (itself
/// the first) among the points of `tree`: what suggest_radii() takes the median of. `tree` may be
/// built on `points` or, for a cloud read in chunks, on a part of it.
[[nodiscard]] std::vector<double> probe_neighbor_distances(const KdTree& tree, const Points& points, int neighbor_count);

/// suggest_radii() from the probes' distances to their neighbor_count-th nearest sample: r is
/// their median (their largest where the median is 0: many duplicates), R = offset_factor · r.
/// @throws std::invalid_argument if every distance is 0 (all probed points coincide)
[[nodiscard]] SuggestedRadii radii_from_probe_distances(std::vector<double> distances, double offset_factor = 10.0);

}  // namespace vcm
