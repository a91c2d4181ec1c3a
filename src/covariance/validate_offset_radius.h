// src/covariance/validate_offset_radius.h — the range of R that V(p) can be computed for
// (internal to the covariance stage).
#pragma once

#include "common/validate.h"
#include "vcm/covariance/voronoi_covariance.h"

#include <cstdio>
#include <stdexcept>

namespace vcm::detail {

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
