// include/vcm/covariance/convolve.h — convolution of the VCM by a kernel (eq. 2.2, §4.2).
#pragma once

#include "vcm/types.h"

namespace vcm {

/// The convolution kernels χ of §4.2.
enum class Kernel {
  Ball,  //!< χ = indicator of B(0,r): V∗χ_r(x) = Σ_{p ∈ C ∩ B(x,r)} V(p)   (eq. 2.2)
  Hat,   //!< χ(y) = max(0, 1 − |y|/r): the Lipschitz hat max(0, r − |y|) divided by r, so the
         //!< weight is 1 at the centre and the result has the units of the ball sum. Paper §4.2
         //!< prints max(0, r − ‖y‖²), which is not homogeneous in r; we use |y| (docs/method.md).
  Knn,   //!< Σ over the k nearest samples of x (x itself included), CGAL's variant
};

/// Options of convolve(); the defaults live here and nowhere else.
struct ConvolveOptions {
  Kernel kernel = Kernel::Ball;          //!< which χ
  int neighbor_count = 50;               //!< k, for Kernel::Knn only
  int threads = 0;                       //!< 0 = all cores; results equal up to summation order
  ProgressCallback progress = nullptr;   //!< called from the calling thread only
};

/// Convolved VCM at every input point (eq. 2.2 and §4.2): entry i is Σ_p χ(p − points.row(i)) V(p).
/// The ball kernel is answered as a range sum by a kd-tree whose nodes hold their subtree's
/// matrix sum, so its cost follows the ball's boundary, not the number of points inside; the
/// queries walk the tree in groups of nearby points (a dual-tree traversal), which share the walk.
///
/// @param[in] points              #P by 3, the same points that `vcm` belongs to
/// @param[in] vcm                 #P matrices, entry i for points.row(i) (from compute_vcm)
/// @param[in] convolution_radius  r > 0 (ignored by Kernel::Knn)
/// @param[in] options             kernel, k, threads, progress
/// @return #P symmetric matrices, entry i is the convolved VCM at points.row(i)
/// @throws std::invalid_argument naming the parameter if sizes differ, a matrix is not finite,
///         r <= 0 or k < 1
[[nodiscard]] CovarianceList convolve(const Points& points, const CovarianceList& vcm,
                                      double convolution_radius,
                                      const ConvolveOptions& options = {});

}  // namespace vcm
