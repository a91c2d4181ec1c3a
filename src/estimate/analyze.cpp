// src/estimate/analyze.cpp — §7.2 steps 2a–2c for every point.
#include "vcm/estimate/analyze.h"

#include "common/validate.h"

#include "common/parallel.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <stdexcept>
#include <string>

namespace vcm {

Analysis analyze(const Points& points, const CovarianceList& convolved, const AnalyzeOptions& options) {
  detail::validate_size("convolved", convolved.size(), points.rows());
  const Eigen::Index count = points.rows();
  Analysis analysis;
  analysis.eigenvalues.resize(count, 3);
  analysis.normals.resize(count, 3);
  analysis.middle_directions.resize(count, 3);
  analysis.edge_directions.resize(count, 3);
  analysis.edge_scores.resize(count);
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  if (options.orientation_centre) centroid = options.orientation_centre->transpose();
  else if (count > 0) centroid = points.colwise().mean();
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    // §7.2 step 2a: diagonalise (QR iterations, accurate for the small eigenvalues too).
    const Eigen::SelfAdjointEigenSolver<Covariance> solver(convolved[k]);
    const Eigen::Vector3d ascending = solver.eigenvalues();
    // Step 2b: sort by decreasing eigenvalue, l1 ≥ l2 ≥ l3.
    Eigen::Vector3d e1 = solver.eigenvectors().col(2);
    const Eigen::Vector3d e2 = solver.eigenvectors().col(1);
    if (e1.dot((points.row(i) - centroid).transpose()) < 0.0) e1 = -e1;
    analysis.eigenvalues.row(i) << ascending[2], ascending[1], ascending[0];
    analysis.normals.row(i) = e1.transpose();
    analysis.middle_directions.row(i) = e2.transpose();
    analysis.edge_directions.row(i) = e1.cross(e2).transpose();  // e3, right-handed
    // Step 2c: r(p) = λ2 / (λ1 + λ2 + λ3).
    const double trace = ascending.sum();
    analysis.edge_scores[i] = trace > 0.0 ? ascending[1] / trace : 0.0;
  });
  return analysis;
}

}  // namespace vcm
