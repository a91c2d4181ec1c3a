// src/estimate/validate_analysis.h — the size check of an Analysis that the estimate stages take
// (internal).
#pragma once

#include "common/validate.h"
#include "vcm/estimate/analyze.h"

namespace vcm::detail {

/// Every array of an Analysis (analyze()) holds one row per point.
inline void validate_analysis(const Analysis& analysis, Eigen::Index point_count) {
  for (const Eigen::Index rows : {analysis.eigenvalues.rows(), analysis.normals.rows(), analysis.middle_directions.rows(),
                                  analysis.edge_directions.rows(), analysis.edge_scores.rows()})
    validate_size("analysis", static_cast<std::size_t>(rows), point_count);
}

}  // namespace vcm::detail
