// include/vcm/montecarlo/convolve_nd.h — convolution of a d-dimensional VCM (eq. 2.2, §4.2).
//
// In: #P by d points and one d×d matrix per point (from ray_vcm, monte_carlo_vcm or planar_vcm).
// Out: the convolved matrix at every point. The 3D counterpart is vcm::convolve (convolve.h).
#pragma once

#include "vcm/covariance/convolve.h"  // vcm::Kernel
#include "vcm/montecarlo/points_nd.h"

namespace vcm {

/// Options of convolve_nd(); the defaults live here and nowhere else.
struct ConvolveNdOptions {
  Kernel kernel = Kernel::Ball;  //!< Ball or Hat (χ(y) = max(0, 1 − |y|/r), as convolve.h) or Knn
  int neighbor_count = 50;       //!< k, for Kernel::Knn only
  int threads = 0;               //!< 0 = all cores; results do not depend on it
};

/// Entry i is Σ_p χ(p − points.row(i)) V(p) (eq. 2.2; ball: Σ over C ∩ B(pᵢ, r), boundary
/// excluded), summed in the kd-tree's leaf order, so the result does not depend on the thread
/// count. Cost per point follows the number of samples in B(pᵢ, r).
///
/// @param[in] points              #P by d
/// @param[in] vcm                 #P d×d matrices, entry i for points.row(i)
/// @param[in] convolution_radius  r > 0 (ignored by Kernel::Knn)
/// @param[in] options             kernel, k, threads
/// @return #P symmetric d×d matrices
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0 or k < 1
[[nodiscard]] CovarianceListNd convolve_nd(const PointsNd& points, const CovarianceListNd& vcm,
                                           double convolution_radius, const ConvolveNdOptions& options = {});

}  // namespace vcm
