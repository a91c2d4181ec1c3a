// include/vcm/estimate/analyze.h — eigen-analysis of convolved VCM matrices (§6, §7.2).
#pragma once

#include "vcm/types.h"

#include <optional>

namespace vcm {

/// Per-point eigen-analysis of the convolved VCM, one row per point.
struct Analysis {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> eigenvalues;  //!< #P by 3: l1 ≥ l2 ≥ l3
  Points normals;           //!< #P by 3: e1, unit (§6); sign: see analyze()
  Points edge_directions;   //!< #P by 3: e3, unit (§7.2, the direction of a sharp edge)
  Points middle_directions; //!< #P by 3: e2, unit
  Eigen::VectorXd edge_scores;  //!< #P: l2/(l1+l2+l3) (§7.2 step 2c); 0 when l1+l2+l3 = 0
};

/// Options of analyze().
struct AnalyzeOptions {
  int threads = 0;  //!< 0 = all cores
  /// c of the normals' sign rule below; empty: the centroid of `points`. A part of a cloud (a
  /// tile, pipeline/tiles.h) passes the whole cloud's centroid, so that its signs are the whole's.
  std::optional<Eigen::Vector3d> orientation_centre{};
};

/// Diagonalises every matrix (§7.2 steps 2a–2c): eigenvalues sorted l1 ≥ l2 ≥ l3, normal = e1,
/// edge direction = e3, edge_score = l2/(l1+l2+l3).
/// The VCM gives an unoriented normal; we orient each e1 so that e1·(p − c) ≥ 0, c the centroid
/// of the cloud (outward on star-shaped closed clouds) or options.orientation_centre. e3 is oriented so that e1 × e2 = e3.
///
/// @param[in] points     #P by 3, used only for the sign of the normals
/// @param[in] convolved  #P symmetric matrices (from convolve)
/// @return the per-point Analysis
[[nodiscard]] Analysis analyze(const Points& points, const CovarianceList& convolved,
                               const AnalyzeOptions& options = {});

}  // namespace vcm
