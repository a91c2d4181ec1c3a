// include/vcm/sample/implicit_surface.h — implicit surfaces F(x) = 0 clipped by a box: their exact
// differential geometry at a point (from ∇F and the Hessian of F), and area-uniform samples.
//
// In: an ImplicitSurface (F, ∇F, ∇²F as function objects, an axis-aligned clipping box, the
// border curves of an open patch) and a point, or a point count and a seed. Out: the unit
// normal, principal curvatures and directions at the point (ImplicitGroundTruth), #P by 3 points
// on the surface, or the Euclidean distances of points to the border. The seven implicit shapes of `vcm sample` (ellipsoid, tanglecube, ...) are
// built on these: implicit_shape_surface() gives their definitions, sample_shape() the normalised
// clouds with ground truth.
//
// Conventions are those of sample_shapes.h (paper §6 (ii)): n = ∇F / |∇F| and κ are the
// eigenvalues of dn, so F = |x|² − ρ² (negative inside, n outward) has κ1 = κ2 = +1/ρ; |κ1| ≥ |κ2|.
#pragma once

#include "vcm/sample/sample_shapes.h"
#include "vcm/types.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

namespace vcm {

/// One smooth piece of the border of an open patch: the curve t ↦ at(t), t ∈ [start, end].
struct BorderCurve {
  std::function<Eigen::Vector3d(double)> at;
  double start = 0.0;
  double end = 1.0;
};

/// The part of {x : F(x) = 0} inside an axis-aligned box. F must be C² near the surface with ∇F ≠ 0
/// on it (a regular level set), so that n = ∇F / |∇F| is the normal field the ground truth uses.
struct ImplicitSurface {
  std::function<double(const Eigen::Vector3d&)> value;             //!< F(x)
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> gradient;  //!< ∇F(x)
  std::function<Eigen::Matrix3d(const Eigen::Vector3d&)> hessian;   //!< ∇²F(x), symmetric
  Eigen::Vector3d box_min = Eigen::Vector3d::Constant(-1.0);  //!< clipping box, lower corner
  Eigen::Vector3d box_max = Eigen::Vector3d::Constant(1.0);   //!< clipping box, upper corner
  /// Empty for a closed surface (the box holds all of F = 0, strictly inside). For an open patch:
  /// the border, where F = 0 meets the box faces, as smooth curves (border_distances() measures
  /// to them; the sampler does not use them).
  std::vector<BorderCurve> border;
};

/// Differential geometry of the level set of F at a point (conventions of sample_shapes.h).
struct ImplicitGroundTruth {
  Eigen::Vector3d normal;  //!< ∇F / |∇F|
  double k1 = 0.0;         //!< principal curvatures, eigenvalues of dn, |k1| >= |k2|
  double k2 = 0.0;
  Eigen::Vector3d d1;  //!< unit principal direction of k1; NaN where |k1| = |k2| (see below)
  Eigen::Vector3d d2;  //!< n × d1; NaN with d1
};

/// The ground truth at `point` of F = 0 (elsewhere: of the level set of F through it).
///
/// dn = (I − n nᵀ) ∇²F / |∇F| on tangent vectors (the derivative of ∇F / |∇F|), so in an
/// orthonormal tangent frame T the shape operator is the symmetric TᵀHT / |∇F| and κ1, κ2, d1, d2
/// are its eigenpairs. The directions are NaN where ||κ1| − |κ2|| <= 1e-9 |κ1| (umbilics, flat
/// points, and saddles with κ1 = −κ2, where the order by magnitude cannot tell d1 from d2).
///
/// @throws std::invalid_argument when ∇F(point) is zero or not finite
[[nodiscard]] ImplicitGroundTruth implicit_ground_truth(const ImplicitSurface& surface,
                                                        const Eigen::Vector3d& point);

/// Half-width of the sampling shell of sample_implicit_surface(), as a fraction of the clipping
/// box's diagonal.
inline constexpr double kImplicitShellHalfWidth = 1e-3;

/// `count` points uniform by area on the surface inside the clipping box.
///
/// Points are drawn uniform in the box enlarged by 2ε on every side, those in the shell
/// |F| / |∇F| < ε are kept (ε = kImplicitShellHalfWidth × box diagonal) and projected onto F = 0 by
/// Newton steps along the gradient, x ← x − F ∇F / |∇F|², until |F| / |∇F| < 1e-13 × diagonal;
/// a point that fails to converge in 30 steps or lands outside the (unenlarged) box is dropped,
/// and drawing goes on until `count` points. The enlargement lets the shell of a surface point
/// next to a box face be drawn in full, so the border is not undersampled.
///
/// Bias: |F| / |∇F| is the distance to the surface up to O(t² κ) terms and the projection follows
/// the normal up to a tangential drift O(t²), so the density on the surface is uniform up to a
/// relative error O(ε κ) (κ: the largest curvature of the surface and of the level sets near it,
/// |∇F| variations included); because the shell is symmetric about F = 0 to first order the
/// first-order terms cancel and the error is in fact O((ε κ)²) for a smooth surface. ε must be
/// small against the surface's smallest feature (radius of curvature, gap between sheets).
/// The cost is about (box volume) / (2 ε area) draws per point (~100 for the shapes of
/// sample_shape()).
///
/// Deterministic for a seed (the same surface random stream as sample_shape() uses).
///
/// @param[in] surface  F, ∇F and the box (the Hessian and border are not used)
/// @param[in] count    number of points, 0 allowed
/// @param[in] seed     random seed
/// @return count by 3, in drawing order
/// @throws std::invalid_argument when a function object is empty or the box is empty or not finite;
///         std::runtime_error when 1000 × count + 10⁷ draws did not give `count` points (the box
///         holds too little of the surface)
[[nodiscard]] Points sample_implicit_surface(const ImplicitSurface& surface, std::size_t count,
                                             unsigned seed);

/// Euclidean distance from each point to the nearest point of surface.border (+inf when it is
/// empty). Each curve is cut into 64 chords of equal parameter range; the chords within half the
/// longest chord of the nearest one are searched by golden section on the curve's parameter, so
/// the result is the exact distance up to rounding provided no curve bends by more than ~90° along
/// one chord and the distance to the curve has one minimum along each chord (the point is not
/// near a centre of curvature of the border).
///
/// @param[in] surface  its border
/// @param[in] points   #P by 3
/// @return #P
[[nodiscard]] Eigen::VectorXd border_distances(const ImplicitSurface& surface, const Points& points);

/// True for the seven implicit shapes of sample_shape(): Ellipsoid, Tanglecube, ImplicitTorus,
/// OpenCylinder, Saddle, Paraboloid, Cassini.
[[nodiscard]] bool is_implicit_shape(Shape shape);

/// The definition of an implicit shape before normalisation (equations and boxes in
/// docs/ground_truth.md; sample_shape() scales the samples to the unit ball).
///
/// @throws std::invalid_argument when !is_implicit_shape(shape)
[[nodiscard]] ImplicitSurface implicit_shape_surface(Shape shape);

}  // namespace vcm
