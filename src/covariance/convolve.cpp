// src/covariance/convolve.cpp — eq. 2.2 and the §4.2 kernels at every input point.
#include "vcm/covariance/convolve.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "spatial/matrix_sum_tree.h"
#include "spatial/spatial_order.h"
#include "vcm/spatial/kd_tree.h"

#include <tbb/task_arena.h>

#include <optional>
#include <stdexcept>
#include <string>

namespace vcm {

CovarianceList convolve(const Points& points, const CovarianceList& vcm, double convolution_radius,
                        const ConvolveOptions& options) {
  detail::validate_size("vcm", vcm.size(), points.rows());
  detail::validate_points(points, 1);
  for (std::size_t i = 0; i < vcm.size(); ++i)
    if (!vcm[i].allFinite()) throw std::invalid_argument("vcm: matrix " + std::to_string(i) + " has a non-finite entry");
  if (options.kernel == Kernel::Knn) {
    if (options.neighbor_count < 1)
      throw std::invalid_argument("neighbor_count (k) must be >= 1, got " + std::to_string(options.neighbor_count));
    CovarianceList result(vcm.size());
    const std::vector<std::uint32_t> order = detail::spatial_order(points);  // cache-friendly visits
    const KdTree tree(points);
    detail::for_each_index(result.size(), options.threads, options.progress, [&](std::size_t k) {
      const std::size_t i = order[k];
      thread_local std::vector<Neighbor> neighbors;
      tree.nearest(points.row(static_cast<Eigen::Index>(i)).transpose(), options.neighbor_count, neighbors);
      Covariance sum = Covariance::Zero();
      for (const Neighbor& neighbor : neighbors) sum += vcm[static_cast<std::size_t>(neighbor.index)];
      result[i] = sum;
    });
    return result;
  }
  detail::validate_positive(convolution_radius, "convolution_radius");
  // The tree's build runs its halves in parallel: within `threads` workers.
  std::optional<detail::MatrixSumTree> tree;
  tbb::task_arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic).execute([&] { tree.emplace(points, vcm); });
  // eq. 2.2: V∗χ_r(x) = Σ_{p ∈ C ∩ B(x,r)} V(p); §4.2: the hat weighs each term by 1 − |x−p|/r.
  return options.kernel == Kernel::Ball ? tree->ball_sums(convolution_radius, options.threads, options.progress)
                                        : tree->hat_sums(convolution_radius, options.threads, options.progress);
}

}  // namespace vcm
