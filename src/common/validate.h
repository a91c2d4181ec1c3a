// src/common/validate.h — parameter checks shared by the stage entry points (internal).
// Each throws std::invalid_argument whose message names the parameter (CLI exit code 1).
#pragma once

#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/types.h"

#include <cstdio>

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

// V(p) grows as R⁵ (eq. 2.1) and the convolution adds many of them: outside this range R⁵
// overflows to inf or underflows to 0 (and squared distances to denormals), and NaN follows.
inline void validate_offset_radius(double offset_radius) {
  validate_positive(offset_radius, "offset_radius");
  if (offset_radius < kSmallestOffsetRadius || offset_radius > kLargestOffsetRadius) {
    char message[160];
    std::snprintf(message, sizeof message,
                  "offset_radius must lie within [%g, %g] (V grows as R^5), got %g: rescale the "
                  "coordinates", kSmallestOffsetRadius, kLargestOffsetRadius, offset_radius);
    throw std::invalid_argument(message);
  }
}

}  // namespace vcm::detail
