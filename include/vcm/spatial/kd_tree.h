// include/vcm/spatial/kd_tree.h — nearest-neighbour and radius queries on a point cloud.
//
// In: #P by 3 points (the tree keeps its own copy in Morton order, 28 bytes per point, so that a
// query's points are close in memory; the caller's matrix may go away). Out: row indices into them.
// nanoflann is hidden behind a PImpl; radii are true radii (not squared), distances returned are
// squared and named so. Const queries may run concurrently from any number of threads.
#pragma once

#include "vcm/types.h"

#include <memory>
#include <vector>

namespace vcm {

/// One neighbour: its row in the points and its squared distance to the query.
struct Neighbor {
  Eigen::Index index = -1;
  double squared_distance = 0.0;
};

class KdTree {
 public:
  /// Builds the tree over `points` (copied: they need not outlive the tree).
  explicit KdTree(const Points& points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;             // the index refers to its own adaptor
  KdTree& operator=(const KdTree&) = delete;

  /// The nearest point to `query` (ties: any of them).
  [[nodiscard]] Neighbor nearest(const Eigen::Vector3d& query) const;

  /// The `count` nearest points to `query`, closest first (fewer if the cloud is smaller).
  void nearest(const Eigen::Vector3d& query, int count, std::vector<Neighbor>& result) const;

  /// Every point within `radius` of `query` (|p − query| ≤ radius), in no particular order.
  void within_radius(const Eigen::Vector3d& query, double radius,
                     std::vector<Neighbor>& result) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vcm
