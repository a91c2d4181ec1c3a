// src/spatial/kd_tree.cpp — nanoflann behind vcm::KdTree.
#include "vcm/spatial/kd_tree.h"

#include "spatial/spatial_order.h"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>

namespace vcm {
namespace {

// nanoflann's dataset adaptor concept over a row-major Points matrix (no copy of its own).
struct PointsAdaptor {
  const Points& points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const {
    return static_cast<std::size_t>(points.rows());
  }
  [[nodiscard]] double kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return points(static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(dim));
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                                  PointsAdaptor, 3, std::size_t>;

// The tree indexes a copy of the points in Morton order (spatial_order.h): a leaf's points are
// then next to each other in memory, so a query reads a few cache lines instead of one per point
// (the 64-nearest queries of features() on 200k points ran about 2× faster). Indices are mapped
// back to the caller's rows.
Points morton_sorted(const Points& points, const std::vector<std::uint32_t>& order) {
  Points sorted(points.rows(), 3);
  for (std::size_t k = 0; k < order.size(); ++k) sorted.row(static_cast<Eigen::Index>(k)) = points.row(order[k]);
  return sorted;
}

}  // namespace

// Points per leaf. The leaves hold neighbouring rows of the Morton-ordered copy, so a leaf is a
// few cache lines and larger leaves cost little to scan: 1M icosahedron points, the border test's
// 64-nearest searches 1.95-2.11 s with 16, 1.85-2.03 s with 32, 2.04-2.31 s with 64; the sites'
// 2-nearest 0.49-0.50 s with 16, 0.46-0.48 s with 32.
constexpr std::size_t kLeafSize = 32;

struct KdTree::Impl {
  explicit Impl(const Points& points)
      : row_of(detail::spatial_order(points)),
        sorted(morton_sorted(points, row_of)),
        adaptor{sorted},
        index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    index.buildIndex();
  }
  [[nodiscard]] Eigen::Index row(std::size_t sorted_index) const { return static_cast<Eigen::Index>(row_of[sorted_index]); }
  std::vector<std::uint32_t> row_of;  // sorted position → the caller's row
  Points sorted;
  PointsAdaptor adaptor;
  Index index;
};

KdTree::KdTree(const Points& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;


Neighbor KdTree::nearest(const Eigen::Vector3d& query) const {
  std::size_t index = 0;
  double squared_distance = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &squared_distance);
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return Neighbor{impl_->row(index), squared_distance};
}

void KdTree::nearest(const Eigen::Vector3d& query, int count, std::vector<Neighbor>& result) const {
  const std::size_t wanted =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(count, 0)), impl_->adaptor.kdtree_get_point_count());
  thread_local std::vector<std::size_t> indices;
  thread_local std::vector<double> squared_distances;
  indices.resize(wanted);
  squared_distances.resize(wanted);
  const std::size_t found =
      impl_->index.knnSearch(query.data(), wanted, indices.data(), squared_distances.data());
  result.resize(found);
  for (std::size_t i = 0; i < found; ++i)
    result[i] = Neighbor{impl_->row(indices[i]), squared_distances[i]};
}

void KdTree::within_radius(const Eigen::Vector3d& query, double radius,
                           std::vector<Neighbor>& result) const {
  thread_local std::vector<std::pair<std::size_t, double>> matches;
  matches.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  // nanoflann keeps distances strictly below its bound; the next double up makes it |p − q| ≤ radius.
  const double bound = std::nextafter(radius * radius, std::numeric_limits<double>::infinity());
  impl_->index.radiusSearch(query.data(), bound, matches, params);
  result.resize(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i)
    result[i] = Neighbor{impl_->row(matches[i].first), matches[i].second};
}

}  // namespace vcm
