// src/montecarlo/convolve_nd.cpp — see include/vcm/montecarlo/convolve_nd.h.
#include "vcm/montecarlo/convolve_nd.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "vcm/montecarlo/kd_tree_nd.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm {

CovarianceListNd convolve_nd(const PointsNd& points, const CovarianceListNd& vcm, double convolution_radius,
                             const ConvolveNdOptions& options) {
  if (points.rows() < 1) throw std::invalid_argument("points: 0 given, at least 1 is needed");
  detail::validate_size("vcm", vcm.size(), points.rows());
  const Eigen::Index dimension = points.cols();
  for (const Eigen::MatrixXd& matrix : vcm)
    if (matrix.rows() != dimension || matrix.cols() != dimension)
      throw std::invalid_argument("vcm: a matrix is not " + std::to_string(dimension) + "×" + std::to_string(dimension));
  if (options.kernel == Kernel::Knn) {
    if (options.neighbor_count < 1)
      throw std::invalid_argument("neighbor_count must be >= 1, got " + std::to_string(options.neighbor_count));
  } else {
    detail::validate_positive(convolution_radius, "convolution_radius");
  }
  const KdTreeNd tree(points);
  CovarianceListNd result(vcm.size());
  detail::for_each_index(vcm.size(), options.threads, nullptr, [&](std::size_t i) {
    thread_local std::vector<Neighbor> neighbors;
    const Eigen::VectorXd x = points.row(static_cast<Eigen::Index>(i)).transpose();
    if (options.kernel == Kernel::Knn)
      tree.nearest(x.data(), options.neighbor_count, neighbors);
    else
      tree.within_radius(x.data(), convolution_radius, neighbors);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dimension, dimension);
    for (const Neighbor& neighbor : neighbors) {
      // eq. 2.2: Σ_p χ(p − x) V(p); hat: χ = 1 − |p − x|/r (convolve.h)
      const double weight =
          options.kernel == Kernel::Hat ? 1.0 - std::sqrt(neighbor.squared_distance) / convolution_radius : 1.0;
      if (weight > 0.0) sum += weight * vcm[static_cast<std::size_t>(neighbor.index)];
    }
    result[i] = sum;
  });
  return result;
}

}  // namespace vcm
