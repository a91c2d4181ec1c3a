// src/montecarlo/kd_tree_nd.cpp — nanoflann (dynamic dimension) behind vcm::KdTreeNd.
#include "vcm/montecarlo/kd_tree_nd.h"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace vcm {
namespace {

// nanoflann's dataset adaptor concept over the row-major PointsNd matrix (no copy).
struct PointsNdAdaptor {
  const PointsNd& points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points.rows()); }
  [[nodiscard]] double kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return points(static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(dim));
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsNdAdaptor>,
                                                  PointsNdAdaptor, -1, std::size_t>;

// nanoflann result-set concept that only counts the points closer than its bound.
class CountResultSet {
 public:
  explicit CountResultSet(double squared_radius) : squared_radius_(squared_radius) {}
  void init() { count_ = 0; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(double squared_distance, std::size_t /*index*/) {
    if (squared_distance < squared_radius_) ++count_;
    return true;
  }
  [[nodiscard]] double worstDist() const { return squared_radius_; }

 private:
  double squared_radius_;
  std::size_t count_ = 0;
};

}  // namespace

struct KdTreeNd::Impl {
  explicit Impl(PointsNd own_points)
      : points(std::move(own_points)),
        adaptor{points},
        index(static_cast<int>(points.cols()), adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    index.buildIndex();
  }
  PointsNd points;  // owned: the adaptor and the index refer to it
  PointsNdAdaptor adaptor;
  Index index;
};

namespace {

// nanoflann keeps distances strictly below its bound; the next double up makes the ball closed.
double closed_bound(double radius) { return std::nextafter(radius * radius, std::numeric_limits<double>::infinity()); }

}  // namespace

KdTreeNd::KdTreeNd(PointsNd points) {
  if (points.rows() < 1) throw std::invalid_argument("KdTreeNd: points: at least 1 point is needed");
  if (points.cols() < 1) throw std::invalid_argument("KdTreeNd: points: at least 1 coordinate is needed");
  impl_ = std::make_unique<Impl>(std::move(points));
}
KdTreeNd::~KdTreeNd() = default;
KdTreeNd::KdTreeNd(KdTreeNd&&) noexcept = default;
KdTreeNd& KdTreeNd::operator=(KdTreeNd&&) noexcept = default;

const PointsNd& KdTreeNd::points() const { return impl_->points; }
int KdTreeNd::dimension() const { return static_cast<int>(impl_->points.cols()); }

Neighbor KdTreeNd::nearest(const double* query) const {
  std::size_t index = 0;
  double squared_distance = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &squared_distance);
  impl_->index.findNeighbors(result, query, nanoflann::SearchParams());
  return Neighbor{static_cast<Eigen::Index>(index), squared_distance};
}

void KdTreeNd::nearest(const double* query, int count, std::vector<Neighbor>& result) const {
  const std::size_t wanted = std::min<std::size_t>(static_cast<std::size_t>(std::max(count, 0)),
                                                   impl_->adaptor.kdtree_get_point_count());
  thread_local std::vector<std::size_t> indices;
  thread_local std::vector<double> squared_distances;
  indices.resize(wanted);
  squared_distances.resize(wanted);
  const std::size_t found = impl_->index.knnSearch(query, wanted, indices.data(), squared_distances.data());
  result.resize(found);
  for (std::size_t i = 0; i < found; ++i)
    result[i] = Neighbor{static_cast<Eigen::Index>(indices[i]), squared_distances[i]};
}

void KdTreeNd::within_radius(const double* query, double radius, std::vector<Neighbor>& result) const {
  thread_local std::vector<std::pair<std::size_t, double>> matches;
  matches.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->index.radiusSearch(query, closed_bound(radius), matches, params);
  result.resize(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i)
    result[i] = Neighbor{static_cast<Eigen::Index>(matches[i].first), matches[i].second};
}

std::size_t KdTreeNd::count_within_radius(const double* query, double radius) const {
  CountResultSet counter(closed_bound(radius));
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->index.radiusSearchCustomCallback(query, counter, params);
  return counter.size();
}

}  // namespace vcm
