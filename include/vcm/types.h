// include/vcm/types.h — value types shared by every stage of vcm.
//
// Points are #P by 3 row-major doubles (one row per point, in input order), so a NumPy (N,3)
// float64 array or a std::vector of xyz triples maps onto them without reordering.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

namespace vcm {

/// #P by 3, one row per point, double precision.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A symmetric 3×3 covariance matrix (a value of the Voronoi covariance measure).
using Covariance = Eigen::Matrix3d;

/// One Covariance per point, entry i for points.row(i). Matrix3d has no alignment requirement,
/// so a plain std::vector is safe.
using CovarianceList = std::vector<Covariance>;

/// Progress report: `done` of `total` work items finished. Called from the calling thread only.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

}  // namespace vcm
