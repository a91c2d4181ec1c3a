// src/spatial/leaf_ball_sums.h — the ball kernel of eq. 2.2 between two leaves of the range-sum
// tree, in SIMD lanes (internal to the convolution stage).
//
// In: up to kLeafLanes query points (three coordinate rows) with their running sums (six rows,
// the packed symmetric matrix), and the points and packed matrices of a source leaf. Out: for each
// query i, sums[k][i] += Σ_p [|p − x_i|² ≤ r²] · matrices[p][k], the closed ball, p in order.
// One query per lane, so every lane adds its points in the same order as a loop per query would:
// the sums are bit-identical whatever the vector width, and equal to that loop's.
#pragma once

#include "common/simd.h"
#include "spatial/matrix_sum_tree.h"

#include <cstdint>

namespace vcm::detail {

/// Queries per call: the range-sum tree's leaf size.
constexpr std::uint32_t kLeafLanes = 16;

/// One leaf's queries. Each row must be readable for kLeafLanes entries (the caller pads it);
/// only the first `count` sums are written.
struct LeafQueries {
  const double* coordinates[3];  // x, y, z rows
  double* sums[6];               // xx, xy, xz, yy, yz, zz rows
  std::uint32_t count;           // ≤ kLeafLanes
};

/// One leaf's points and matrices.
struct LeafSources {
  const double* coordinates[3];  // x, y, z rows
  const PackedSymmetric* matrices;
  std::uint32_t count;
};

/// The kernel, for the ball of squared radius `squared_radius`.
void add_ball_sums(const LeafQueries& queries, const LeafSources& sources, double squared_radius,
                   SimdWidth width = widest_simd());

}  // namespace vcm::detail
