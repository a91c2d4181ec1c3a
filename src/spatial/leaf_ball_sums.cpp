// src/spatial/leaf_ball_sums.cpp — see leaf_ball_sums.h.
//
// Why lanes: a pair of leaves that the tree could not settle (neither disjoint from nor inside
// every query ball) has about half of its point pairs inside. A test and a branch per pair was
// mispredicted half of the time; settling queries first by the leaf's bounding sphere cost as
// much again. Here every query of the leaf is tested against every point without branches, 8, 4
// or 2 queries per instruction, each lane adding the point's matrix only where the point is inside.
// The lanes are GCC vector extensions as wide as one register of the target (common/simd.h), so
// the compiler need not decide whether to vectorize.
#include "spatial/leaf_ball_sums.h"

#include <cstring>

namespace vcm::detail {
namespace {

template <typename Lanes, typename LaneMask>
[[gnu::always_inline]] inline void add_ball_sums_in_lanes(const LeafQueries& queries, const LeafSources& sources,
                                                          double squared_radius) {
  constexpr int width = sizeof(Lanes) / sizeof(double);
  static_assert(sizeof(LaneMask) == sizeof(Lanes) && width > 1 && kLeafLanes % width == 0);
  constexpr int blocks = kLeafLanes / width;
  // Local copies, so that the compiler need not check at every point whether the sums overlap
  // the inputs; with AVX-512 they stay in registers.
  Lanes x[3][blocks], sum[6][blocks];
  for (int axis = 0; axis < 3; ++axis) std::memcpy(x[axis], queries.coordinates[axis], sizeof x[axis]);
  for (int k = 0; k < 6; ++k) std::memcpy(sum[k], queries.sums[k], sizeof sum[k]);
  const double *source_x = sources.coordinates[0], *source_y = sources.coordinates[1], *source_z = sources.coordinates[2];
  for (std::uint32_t p = 0; p < sources.count; ++p) {
    const PackedSymmetric& m = sources.matrices[p];
    for (int block = 0; block < blocks; ++block) {
      const Lanes dx = source_x[p] - x[0][block], dy = source_y[p] - x[1][block], dz = source_z[p] - x[2][block];
      const LaneMask inside = dx * dx + dy * dy + dz * dz <= squared_radius;  // all ones or zero
      for (int k = 0; k < 6; ++k) {
        // The same sums either way (m[k] or nothing is added); the fastest form per width: a
        // masked add with AVX-512 and a blend with AVX2 (16 queries against 16 points: 78 and
        // 180 ns, against 101 and 202 ns multiplying by a 1.0/+0.0 weight), and the matrix entry's
        // bits masked with SSE2, which has no blend (385 ns against 398 ns).
        if constexpr (width >= 4)
          sum[k][block] = inside ? sum[k][block] + m[k] : sum[k][block];
        else
          sum[k][block] += (Lanes)(inside & (LaneMask)(Lanes{} + m[k]));
      }
    }
  }
  for (int k = 0; k < 6; ++k) std::memcpy(queries.sums[k], sum[k], queries.count * sizeof(double));
}

#if VCM_X86_SIMD
__attribute__((target("avx512f"))) void add_ball_sums_avx512(const LeafQueries& queries, const LeafSources& sources, double squared_radius) {
  add_ball_sums_in_lanes<Lanes8, LaneMask8>(queries, sources, squared_radius);
}

__attribute__((target("avx2"))) void add_ball_sums_avx2(const LeafQueries& queries, const LeafSources& sources, double squared_radius) {
  add_ball_sums_in_lanes<Lanes4, LaneMask4>(queries, sources, squared_radius);
}
#endif

void add_ball_sums_sse2(const LeafQueries& queries, const LeafSources& sources, double squared_radius) {
  add_ball_sums_in_lanes<Lanes2, LaneMask2>(queries, sources, squared_radius);
}

}  // namespace

void add_ball_sums(const LeafQueries& queries, const LeafSources& sources, double squared_radius, SimdWidth width) {
  switch (width) {
#if VCM_X86_SIMD
    case SimdWidth::Avx512: return add_ball_sums_avx512(queries, sources, squared_radius);
    case SimdWidth::Avx2: return add_ball_sums_avx2(queries, sources, squared_radius);
#else
    case SimdWidth::Avx512:
    case SimdWidth::Avx2:  // not compiled off x86: the two-lane version gives the same sums
#endif
    case SimdWidth::Sse2: return add_ball_sums_sse2(queries, sources, squared_radius);
  }
}

}  // namespace vcm::detail
