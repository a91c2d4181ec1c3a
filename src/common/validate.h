// src/common/validate.h — parameter checks shared by the stage entry points (internal).
// Each throws std::invalid_argument whose message names the parameter (CLI exit code 1).
#pragma once

#include "vcm/types.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vcm::detail {

inline void validate_points(const Points& points, Eigen::Index minimum = 4) {
  if (points.rows() < minimum)
    throw std::invalid_argument("points: " + std::to_string(points.rows()) + " given, at least " +
                                std::to_string(minimum) + " are needed");
  if (!points.allFinite()) throw std::invalid_argument("points: a coordinate is not finite");
}

/// One entry per point: "name: N entries for P points" otherwise.
inline void validate_size(const char* name, std::size_t size, Eigen::Index point_count) {
  if (size != static_cast<std::size_t>(point_count))
    throw std::invalid_argument(std::string(name) + ": " + std::to_string(size) + " entries for " +
                                std::to_string(point_count) + " points");
}

inline void validate_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(name) + " must be a positive finite number, got " +
                                std::to_string(value));
}

}  // namespace vcm::detail
