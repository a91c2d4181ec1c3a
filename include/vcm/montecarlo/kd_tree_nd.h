// include/vcm/montecarlo/kd_tree_nd.h — nearest-neighbour, radius and count queries in R^d.
//
// In: #P by d points (kept by reference: they must outlive the tree), d chosen at run time.
// Out: indices into them. nanoflann (dynamic dimension) is hidden behind a PImpl; radii are true
// radii (not squared), distances returned are squared and named so. Const queries may run
// concurrently from any number of threads. The 3D counterpart is vcm::KdTree (spatial/kd_tree.h).
#pragma once

#include "vcm/montecarlo/points_nd.h"
#include "vcm/spatial/kd_tree.h"  // vcm::Neighbor

#include <cstddef>
#include <memory>
#include <vector>

namespace vcm {

class KdTreeNd {
 public:
  /// Builds the tree over a copy of `points` (pass an rvalue to move them in). #P >= 1.
  explicit KdTreeNd(PointsNd points);
  ~KdTreeNd();
  KdTreeNd(KdTreeNd&&) noexcept;
  KdTreeNd& operator=(KdTreeNd&&) noexcept;
  KdTreeNd(const KdTreeNd&) = delete;  // the index refers to its own adaptor
  KdTreeNd& operator=(const KdTreeNd&) = delete;

  /// The nearest point to `query` (d values; ties: any of them).
  [[nodiscard]] Neighbor nearest(const double* query) const;

  /// The `count` nearest points to `query`, closest first (fewer if the cloud is smaller).
  void nearest(const double* query, int count, std::vector<Neighbor>& result) const;

  /// Every point with |p − query| ≤ radius (the closed ball, as KdTree), in no particular order.
  void within_radius(const double* query, double radius, std::vector<Neighbor>& result) const;

  /// |{p : |p − query| ≤ radius}| without listing them (Fig. 3 step 2b).
  [[nodiscard]] std::size_t count_within_radius(const double* query, double radius) const;

  [[nodiscard]] const PointsNd& points() const;  //!< the tree's own copy
  [[nodiscard]] int dimension() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vcm
