// src/montecarlo/analyze_nd.cpp — see include/vcm/montecarlo/analyze_nd.h.
#include "vcm/montecarlo/analyze_nd.h"

#include "common/validate.h"

#include "common/parallel.h"

#include <Eigen/Eigenvalues>

#include <stdexcept>
#include <string>

namespace vcm {

AnalysisNd analyze_nd(const PointsNd& points, const CovarianceListNd& convolved, const AnalyzeNdOptions& options) {
  detail::validate_size("convolved", convolved.size(), points.rows());
  const Eigen::Index count = points.rows(), dimension = points.cols();
  for (const Eigen::MatrixXd& matrix : convolved)
    if (matrix.rows() != dimension || matrix.cols() != dimension)
      throw std::invalid_argument("convolved: a matrix is not " + std::to_string(dimension) + "×" +
                                  std::to_string(dimension));
  AnalysisNd analysis;
  analysis.eigenvalues.resize(count, dimension);
  analysis.normals.resize(count, dimension);
  analysis.eigenvectors.resize(static_cast<std::size_t>(count));
  analysis.edge_scores.resize(count);
  analysis.normal_cone_dimensions.resize(count);
  const Eigen::RowVectorXd centroid = count > 0 ? Eigen::RowVectorXd(points.colwise().mean())
                                                : Eigen::RowVectorXd::Zero(dimension);
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t slot) {
    const auto i = static_cast<Eigen::Index>(slot);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(convolved[slot]);
    // Eigen sorts ascending; §7.2 step 2b sorts decreasing.
    const Eigen::VectorXd values = solver.eigenvalues().reverse();
    Eigen::MatrixXd vectors = solver.eigenvectors().rowwise().reverse();
    if ((points.row(i) - centroid).dot(vectors.col(0)) < 0.0) vectors.col(0) *= -1.0;
    const double total = values.sum();
    analysis.eigenvalues.row(i) = values.transpose();
    analysis.normals.row(i) = vectors.col(0).transpose();
    analysis.edge_scores[i] = total > 0.0 && dimension > 1 ? values[1] / total : 0.0;  // §7.2 step 2c
    int large = 0;
    for (Eigen::Index k = 0; k < dimension; ++k)
      if (total > 0.0 && values[k] / total >= options.small_eigenvalue_threshold) ++large;
    analysis.normal_cone_dimensions[i] = large;
    analysis.eigenvectors[slot] = std::move(vectors);
  });
  return analysis;
}

}  // namespace vcm
