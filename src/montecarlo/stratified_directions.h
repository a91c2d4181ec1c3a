// src/montecarlo/stratified_directions.h — the certified ray directions of ray_vcm() (internal;
// the tests check their distribution).
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace vcm::detail {

/// The M certified directions ray_vcm() uses for point `stream` with `seed`, M by d (unit rows):
/// the fixed set under the first random rotation drawn from (seed, stream). Exposed for the tests.
[[nodiscard]] Eigen::MatrixXd stratified_directions(int dimension, int direction_count, std::uint64_t seed,
                                                    std::uint64_t stream);
}  // namespace vcm::detail
