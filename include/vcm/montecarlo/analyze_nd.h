// include/vcm/montecarlo/analyze_nd.h — eigen-analysis of d-dimensional convolved VCM matrices
// (§6, §7 in any dimension).
//
// In: #P by d points and one convolved d×d matrix per point (convolve_nd). Out: per point the
// eigenvalues l1 ≥ … ≥ ld, the normal e1, all eigenvectors, the edge score l2/Σl and the number of
// eigenvalues that are not small, which estimates the dimension of the normal cone (§7).
#pragma once

#include "vcm/montecarlo/points_nd.h"

namespace vcm {

/// Per-point eigen-analysis, one row (or entry) per point.
struct AnalysisNd {
  PointsNd eigenvalues;            //!< #P by d: l1 ≥ l2 ≥ … ≥ ld
  PointsNd normals;                //!< #P by d: e1, unit, oriented as in analyze() (away from the centroid)
  CovarianceListNd eigenvectors;   //!< #P d×d matrices, column k = e_{k+1} (column 0 = the normal)
  Eigen::VectorXd edge_scores;     //!< #P: l2/(l1+…+ld) (§7.2 step 2c); 0 when the sum is 0
  Eigen::VectorXi normal_cone_dimensions;  //!< #P: #{k : l_k/Σl ≥ small_eigenvalue_threshold}
};

/// Options of analyze_nd(); the defaults live here and nowhere else.
struct AnalyzeNdOptions {
  /// An eigenvalue l_k is "small" (§7) when l_k/Σl < this. The default is the crease score of a
  /// 30° dihedral angle, ½(α − sin α)/α at α = 30° (features.h's threshold_for_angle), the
  /// smallest value a codimension-2 crease of that angle gives to l2/Σl.
  double small_eigenvalue_threshold = 0.022541;
  int threads = 0;  //!< 0 = all cores
};

/// Diagonalises every matrix (Eigen's SelfAdjointEigenSolver). The number s of small eigenvalues
/// estimates the dimension of the piece of the shape through p (§7: in 3D, s = 2 on a face, 1 on
/// an edge, 0 at a corner); normal_cone_dimensions holds d − s: 1 on a smooth hypersurface, 2 on a
/// codimension-2 crease ("hyper-crease"), and so on. edge_score = l2/Σl is the 3D edge score.
///
/// @param[in] points     #P by d, used only for the sign of the normals
/// @param[in] convolved  #P symmetric d×d matrices (from convolve_nd)
/// @param[in] options    threshold, threads
/// @return the per-point AnalysisNd
/// @throws std::invalid_argument if sizes differ
[[nodiscard]] AnalysisNd analyze_nd(const PointsNd& points, const CovarianceListNd& convolved,
                                    const AnalyzeNdOptions& options = {});

}  // namespace vcm
