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

inline void validate_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(name) + " must be a positive finite number, got " +
                                std::to_string(value));
}

}  // namespace vcm::detail
