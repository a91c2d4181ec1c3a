// include/vcm/io/point_cloud.h — the in-memory point cloud that the readers return.
#pragma once

#include "vcm/types.h"

#include <string>
#include <vector>

namespace vcm {

/// A point cloud as read from a file: positions plus every other per-point property, kept.
struct PointCloud {
  Points positions;                      //!< #P by 3 (x y z), in file order
  std::vector<std::string> extra_names;  //!< names of the other per-point properties, file order
  Eigen::MatrixXd extra_values;          //!< #P by extra_names.size(), as doubles
};

}  // namespace vcm
