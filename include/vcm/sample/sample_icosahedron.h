// include/vcm/sample/sample_icosahedron.h — seeded random samples of the regular icosahedron, the
// test shape of the paper's §7.3.1 (sharp edges, noise resilience) and of bench/.
//
// In: a point count, a seed and an optional noise radius. Out: #P by 3 points, uniform by area on
// the surface of the regular icosahedron of circumradius 1 centred at the origin, each moved by a
// random vector uniform in the ball of radius `noise` (the paper's noise model, §7.3.1).
#pragma once

#include "vcm/types.h"

#include <cstddef>

namespace vcm {

/// `count` points uniform by area on the surface of the regular icosahedron of circumradius 1
/// centred at the origin, plus noise uniform in a ball (paper §7.3.1: "a random vector uniformly
/// chosen in a ball of given radius").
///
/// The 12 vertices are the cyclic permutations of (0, ±1, ±φ), φ = (1 + √5)/2, divided by
/// √(1 + φ²) so that they lie on the unit sphere; the 20 faces are the triples of mutually
/// adjacent vertices (edge length 2/√(1 + φ²) ≈ 1.0515). The faces are congruent, so a face is
/// drawn uniformly and a point uniformly inside it (fold of the unit square into the triangle).
///
/// @param[in] count  #P, the number of points returned (0 gives an empty 0 by 3 matrix)
/// @param[in] seed   seed of the std::mt19937_64 that draws every number: the same (count, seed,
///                   noise) give bit-identical points with the same standard library
/// @param[in] noise  radius of the noise ball, >= 0, in the units of the points; 0 (the default)
///                   leaves every point exactly on a face, up to rounding (~1e-16)
/// @return #P by 3, one row per point
/// @throws std::invalid_argument naming `noise` if it is negative or not finite
[[nodiscard]] Points sample_icosahedron(std::size_t count, unsigned seed, double noise = 0.0);

}  // namespace vcm
