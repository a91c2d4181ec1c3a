// src/pipeline/estimate_table.cpp — Estimates as the CLI's output columns (docs/conventions.md):
// estimate_columns() names them, estimate_table() fills them, one source array at a time.
#include "vcm/pipeline/estimate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cassert>
#include <stdexcept>
#include <type_traits>

namespace vcm {
namespace {

void add_names(std::vector<OutputColumn>& columns, std::initializer_list<const char*> names, bool integer = false) {
  for (const char* name : names) columns.push_back({name, integer});
}

std::vector<OutputColumn> numbered(const char* prefix, Eigen::Index count, int first) {
  std::vector<OutputColumn> columns;
  for (Eigen::Index k = 0; k < count; ++k) columns.push_back({prefix + std::to_string(k + first)});
  return columns;
}

bool has_features(const Estimates& estimates) { return estimates.edge.size() > 0; }

}  // namespace

std::vector<OutputColumn> estimate_columns(const Estimates& estimates) {
  std::vector<OutputColumn> columns;
  const Eigen::Index d = estimates.dimension;
  if (estimates.dimension == 2) {
    add_names(columns, {"x", "y", "nx", "ny", "l1", "l2", "k", "edge_score"});
    add_names(columns, {"corner"}, true);
    return columns;
  }
  if (estimates.dimension > 3) {
    for (const char* prefix : {"x", "n"})
      for (const OutputColumn& column : numbered(prefix, d, 0)) columns.push_back(column);
    for (const OutputColumn& column : numbered("l", d, 1)) columns.push_back(column);
    add_names(columns, {"edge_score"});
    return columns;
  }
  add_names(columns, {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score"});
  if (has_features(estimates)) {
    add_names(columns, {"k1", "k2", "d1x", "d1y", "d1z", "d2x", "d2y", "d2z", "mean_abs_curvature"});
    add_names(columns, {"edge"}, true);
    add_names(columns, {"ex", "ey", "ez"});
    add_names(columns, {"corner", "boundary"}, true);
  }
  if (estimates.raw_vcm.rows() > 0) add_names(columns, {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"});
  return columns;
}

namespace {

// The table of estimate_table(); with Released = true each array of `estimates` is freed once
// copied, so that the peak holds the table and one array rather than both whole.
template <bool Released, class EstimatesRef>
Eigen::MatrixXd make_table(const Eigen::Ref<const PointsNd>& points, EstimatesRef& estimates) {
  if (points.cols() != estimates.dimension || points.rows() != estimates.edge_scores.rows())
    throw std::invalid_argument("estimate_table: points are " + std::to_string(points.rows()) + " by " +
                                std::to_string(points.cols()) + ", the estimates are for " +
                                std::to_string(estimates.edge_scores.rows()) + " points in dimension " +
                                std::to_string(estimates.dimension));
  const std::vector<OutputColumn> columns = estimate_columns(estimates);
  const bool features = has_features(estimates), raw = estimates.raw_vcm.rows() > 0;
  Eigen::MatrixXd table(points.rows(), static_cast<Eigen::Index>(columns.size()));
  // One source at a time, each in parallel: each pass streams one array and the table's columns
  // it fills, rather than every array at once.
  Eigen::Index next_column = 0;
  const auto fill = [&](auto& source) {
    const Eigen::Index first = next_column, width = source.cols();
    next_column += width;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16384), [&](const tbb::blocked_range<Eigen::Index>& rows) {
      for (Eigen::Index i = rows.begin(); i != rows.end(); ++i)
        table.row(i).segment(first, width) = source.row(i).template cast<double>();
    });
    if constexpr (Released) source = std::remove_cvref_t<decltype(source)>();
  };
  const auto fill_points = [&] {
    const Eigen::Index width = points.cols();
    next_column += width;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16384), [&](const tbb::blocked_range<Eigen::Index>& rows) {
      for (Eigen::Index i = rows.begin(); i != rows.end(); ++i) table.row(i).head(width) = points.row(i);
    });
  };
  fill_points();
  fill(estimates.normals);
  fill(estimates.eigenvalues);
  if (estimates.dimension == 2) {
    fill(estimates.principal_curvatures);
    fill(estimates.edge_scores);
    fill(estimates.corner);
  } else {
    fill(estimates.edge_scores);
    if (estimates.dimension == 3 && features) {
      fill(estimates.principal_curvatures);
      fill(estimates.principal_directions);
      fill(estimates.mean_abs_curvature);
      fill(estimates.edge);
      fill(estimates.edge_directions);
      fill(estimates.corner);
      fill(estimates.boundary);
    }
    if (estimates.dimension == 3 && raw) fill(estimates.raw_vcm);
  }
  assert(next_column == table.cols());
  return table;
}

}  // namespace

Eigen::MatrixXd estimate_table(const Eigen::Ref<const PointsNd>& points, const Estimates& estimates) {
  return make_table<false>(points, estimates);
}

Eigen::MatrixXd estimate_table(const Eigen::Ref<const PointsNd>& points, Estimates&& estimates) {
  return make_table<true>(points, estimates);
}

}  // namespace vcm
