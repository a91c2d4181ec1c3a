// include/vcm/covariance/cell_second_moment.h — ∫ over (cell ∩ ball) of x xᵀ, exactly.
//
// In: a ConvexCell containing the origin (coordinates centred at the site) and a radius R.
// Out: the symmetric 3×3 matrix ∫_{cell ∩ B(0,R)} x xᵀ dx — the value V(p) of eq. 2.1 when the
// cell is Vor(p) ∩ [−R,R]³.
#pragma once

#include "vcm/types.h"
#include "vcm/voronoi/convex_cell.h"

namespace vcm {

/// Second moment of cell ∩ B(0,R) about the origin (docs/method.md, "Exact integration of cell ∩ ball").
///
/// cell ∩ B is the union of the cones from 0 over the faces. For a face on n·x = h, put
/// y = x − h n in its plane, s = |y|, e = y/s, a² = R² − h². The cone's part inside the ball is
/// the face's part in the disc s ≤ a, whose moments are polynomial ((h/5) ∫ x xᵀ dA over fan
/// triangles and disc sectors); beyond the disc the cone is cut by the sphere and contributes
/// R⁵/5 ∫ ωωᵀ dω. Summed over the faces that is R⁵/5 ∫ ωωᵀ dω over the directions Ω_out where
/// the cell reaches beyond R, and ∫_A ωωᵀ dω = |A|/3 I − ⅙ ∮_∂A (m ωᵀ + ω mᵀ) ds is a closed
/// form on ∂Ω_out, the circles where the faces cross the sphere (along an edge beyond the ball the
/// two faces' parts cancel): no quadrature, one atan2 per face for its sectors' angle and one for
/// its share of |Ω_out| (Van Oosterom–Strackee). Where those boundary terms exceed the result 100
/// times — needle-shaped cells at a radius thousands of times their width, as at R = 20 — each
/// face's ∮ W dθ along its edges (Green's theorem in polar coordinates) is integrated instead,
/// exactly inside the disc and by Gauss–Legendre on panels graded from the foot point beyond it
/// (2–8 nodes per panel by its length/distance ratio; ≈1e-11 relative).
///
/// @param[in] cell     convex cell containing the origin, every face offset h > 0
/// @param[in] radius   R > 0
/// @return ∫_{cell ∩ B(0,R)} x xᵀ dx, symmetric positive semi-definite
[[nodiscard]] Covariance cell_second_moment(const ConvexCell& cell, double radius);

}  // namespace vcm
