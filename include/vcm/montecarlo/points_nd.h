// include/vcm/montecarlo/points_nd.h — value types of the any-dimension paths (paper §3.1, §1).
//
// A cloud in R^d is #P by d row-major doubles (one row per point, input order, d >= 2 chosen at
// run time). Each point's Voronoi covariance is a d×d symmetric matrix. These are the
// dynamic-size counterparts of vcm::Points and vcm::CovarianceList (types.h), which stay 3D.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace vcm {

/// #P by d, one row per point, double precision; d = cols() (at least 2).
using PointsNd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One symmetric d×d matrix per point, entry i for points.row(i).
using CovarianceListNd = std::vector<Eigen::MatrixXd>;

}  // namespace vcm
