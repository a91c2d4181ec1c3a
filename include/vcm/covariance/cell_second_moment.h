// include/vcm/covariance/cell_second_moment.h — ∫ over (cell ∩ ball) of x xᵀ, exactly.
//
// In: a ConvexCell containing the origin (coordinates centred at the site) and a radius R.
// Out: the symmetric 3×3 matrix ∫_{cell ∩ B(0,R)} x xᵀ dx — the value V(p) of eq. 2.1 when the
// cell is Vor(p) ∩ [−R,R]³.
#pragma once

#include "vcm/types.h"
#include "vcm/voronoi/convex_cell.h"

namespace vcm {

/// Second moment of cell ∩ B(0,R) about the origin (design note §2).
///
/// cell ∩ B is the union of the cones from 0 over the faces. For a face on n·x = h, put
/// y = x − h n in its plane, s = |y|, e = y/s, a² = R² − h². Along each ray of the face's fan the
/// radial integral has a closed form W(s) (inside the ball: (h/5)(h²s²/2 nnᵀ + h s³/3 (neᵀ+enᵀ)
/// + s⁴/4 eeᵀ); beyond s = a the cone is cut by the sphere and contributes R⁵/5 ∫ ωωᵀ dω, with
/// W = ⅓[(1−c³) nnᵀ + σ³ (neᵀ+enᵀ) + (2−3c+c³) eeᵀ], c = h/√(h²+s²), σ = s/√(h²+s²)). By Green's
/// theorem in polar coordinates the face integral is ∮ W dθ along its edges, dθ = n·(A×B)/s² dt.
/// Edge pieces inside the ball are polynomial in t and integrated exactly; pieces outside are
/// smooth (s ≥ a) and integrated by Gauss–Legendre on panels graded from the point closest to
/// the face's foot point, so near-degenerate fans stay accurate (2–8 nodes per panel by its length/distance ratio; ≈1e-11 relative).
///
/// @param[in] cell     convex cell containing the origin, every face offset h > 0
/// @param[in] radius   R > 0
/// @return ∫_{cell ∩ B(0,R)} x xᵀ dx, symmetric positive semi-definite
[[nodiscard]] Covariance cell_second_moment(const ConvexCell& cell, double radius);

}  // namespace vcm
