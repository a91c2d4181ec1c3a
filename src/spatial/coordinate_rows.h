// src/spatial/coordinate_rows.h — points stored as an x row, a y row and a z row, each padded, for
// the SIMD kernels of the range-sum tree and the leaf radius search (internal).
//
// In: a point count and a padding. Out: three rows of count + padding doubles; a kernel may read
// `padding` entries from any point of a row (the padding is zeros). The points' entries are not
// initialised until set(): the trees write every point once, from their leaves, in parallel.
#pragma once

#include "vcm/types.h"

#include <algorithm>
#include <cstddef>
#include <memory>

namespace vcm::detail {

class CoordinateRows {
 public:
  CoordinateRows() = default;
  CoordinateRows(std::size_t count, std::size_t padding)
      : stride_(count + padding), values_(std::make_unique_for_overwrite<double[]>(3 * stride_)) {
    for (int axis = 0; axis < 3; ++axis) std::fill_n(values_.get() + axis * stride_ + count, padding, 0.0);
  }

  /// Entry i := row `source_row` of `points`.
  void set(std::size_t i, const Points& points, Eigen::Index source_row) {
    for (int axis = 0; axis < 3; ++axis) values_[axis * stride_ + i] = points(source_row, axis);
  }

  [[nodiscard]] const double* row(int axis) const { return values_.get() + axis * stride_; }

  [[nodiscard]] Eigen::Vector3d position(std::size_t i) const {
    return {values_[i], values_[stride_ + i], values_[2 * stride_ + i]};
  }

 private:
  std::size_t stride_ = 0;
  std::unique_ptr<double[]> values_;
};

}  // namespace vcm::detail
