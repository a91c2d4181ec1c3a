// src/spatial/kd_tree.cpp — nanoflann behind vcm::KdTree.
#include "vcm/spatial/kd_tree.h"

#include <nanoflann.hpp>

namespace vcm {
namespace {

// nanoflann's dataset adaptor concept over the row-major Points matrix (no copy).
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

}  // namespace

struct KdTree::Impl {
  explicit Impl(const Points& points)
      : adaptor{points}, index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    index.buildIndex();
  }
  PointsAdaptor adaptor;
  Index index;
};

KdTree::KdTree(const Points& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

const Points& KdTree::points() const { return impl_->adaptor.points; }

Neighbor KdTree::nearest(const Eigen::Vector3d& query) const {
  std::size_t index = 0;
  double squared_distance = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &squared_distance);
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return Neighbor{static_cast<Eigen::Index>(index), squared_distance};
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
    result[i] = Neighbor{static_cast<Eigen::Index>(indices[i]), squared_distances[i]};
}

void KdTree::within_radius(const Eigen::Vector3d& query, double radius,
                           std::vector<Neighbor>& result) const {
  thread_local std::vector<std::pair<std::size_t, double>> matches;
  matches.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->index.radiusSearch(query.data(), radius * radius, matches, params);
  result.resize(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i)
    result[i] = Neighbor{static_cast<Eigen::Index>(matches[i].first), matches[i].second};
}

}  // namespace vcm
