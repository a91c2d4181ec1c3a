// include/vcm/planar/planar_vcm.h — the exact Voronoi covariance measure of a planar cloud
// (paper §2.1–§2.2, eq. 2.1 in the plane; Fig. 2).
//
// In: #P by 2 points (a sampled curve) and an offset radius R. Out: one symmetric 2×2 matrix per
// point, V(p) = ∫_{Vor(p) ∩ B(p,R)} (x − p)(x − p)ᵀ dx, computed in closed form: the cell is the
// square [−R,R]² around p clipped by the bisectors of p's 2D Delaunay neighbours (CGAL), and the
// polygon ∩ disc is a union of triangles and circular sectors, each with a closed-form moment.
#pragma once

#include "vcm/types.h"

#include <Eigen/Core>

#include <vector>

namespace vcm {

/// #P by 2, one row per point, double precision.
using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// One symmetric 2×2 matrix per point, entry i for points.row(i) (C++17 aligned new makes a
/// std::vector of the vectorisable Matrix2d safe).
using CovarianceList2 = std::vector<Eigen::Matrix2d>;

/// Options of planar_vcm(); the defaults live here and nowhere else.
struct PlanarVcmOptions {
  int threads = 0;                      //!< 0 = all cores; results are identical for any count
  ProgressCallback progress = nullptr;  //!< called from the calling thread only
};

/// Exact V(p) of eq. 2.1 for every point of a planar cloud C, R = offset_radius:
///   V(p) = ∫_{Vor_C(p) ∩ B(p,R)} (x − p)(x − p)ᵀ dx.
/// Each cell is [−R,R]² (⊇ B(0,R)) in coordinates centred at p, clipped by the half-planes
/// {x : (q−p)·x ≤ |q−p|²/2} of the Delaunay neighbours q of p (CGAL::Delaunay_triangulation_2
/// over exact predicates): they include every Voronoi neighbour, so the polygon is the exact
/// cell ∩ square, and neighbours with |q − p| > 2R are skipped (their bisector misses the disc).
/// Cost per point follows the Delaunay degree (6 on average), not the number of samples within
/// 2R. Then polygon_disc_second_moment(). A point given k times (bit-identical) is one site:
/// each copy receives V/k, as in compute_vcm. Collinear clouds are handled (the cells are strips).
///
/// @param[in] points         #P by 2, #P >= 1, finite
/// @param[in] offset_radius  R > 0
/// @param[in] options        threads, progress
/// @return #P symmetric positive semi-definite 2×2 matrices, entry i for points.row(i)
/// @throws std::invalid_argument naming the parameter if #P < 1, a coordinate is not finite or
///         R <= 0 (or outside [1e-75, 1e75], where R⁴ would not be a normal double)
/// \see planar_estimate (convolution, normals, curvature, corners)
[[nodiscard]] CovarianceList2 planar_vcm(const Points2& points, double offset_radius,
                                         const PlanarVcmOptions& options = {});

/// ∫_{G ∩ B(0,R)} x xᵀ dx for a convex polygon G that contains the origin in its interior, in
/// closed form. G ∩ B is cut into the fans from 0 over G's edges: where an edge A→B lies inside
/// the disc the piece is the triangle (0, A, B), with ∫ x xᵀ = (det[A B]/24)(2AAᵀ + 2BBᵀ + ABᵀ +
/// BAᵀ); where it lies outside, the piece is the circular sector from angle θ_A to θ_B, with
///   ∫ x xᵀ = (R⁴/4) ∫_{θ_A}^{θ_B} ωωᵀ dθ,  ∫cos² = Δ/2 + (sin 2θ_B − sin 2θ_A)/4,
///   ∫sin² = Δ/2 − (sin 2θ_B − sin 2θ_A)/4,  ∫cos·sin = −(cos 2θ_B − cos 2θ_A)/4,  Δ = θ_B − θ_A.
///
/// @param[in] polygon  #V by 2 vertices in counter-clockwise order, #V >= 3, origin inside
/// @param[in] radius   R > 0
/// @return the symmetric 2×2 second moment about the origin
[[nodiscard]] Eigen::Matrix2d polygon_disc_second_moment(const Points2& polygon, double radius);

}  // namespace vcm
