// tests/support/analytic_surfaces.h — seeded, area-uniform samples of surfaces whose normals,
// principal curvatures and sharp features are known in closed form.
#pragma once

#include "vcm/types.h"

namespace vcm::testing {

/// A sampled smooth surface with its exact differential geometry at every sample.
struct SurfaceSample {
  Points positions;         //!< #P by 3
  Points normals;           //!< #P by 3, unit, outward
  Eigen::VectorXd k1, k2;   //!< #P: principal curvature magnitudes |κ₁| ≥ |κ₂|
  Points d1, d2;            //!< #P by 3: unit principal directions of k1 and k2
};

/// `count` points uniform by area on the open cylinder x² + y² = radius², |z| ≤ half_length:
/// k1 = 1/radius along the circle, d1 = (−sin θ, cos θ, 0); k2 = 0 along the axis, d2 = (0,0,1).
SurfaceSample cylinder_sample(int count, double radius, double half_length, unsigned seed);

/// `count` points uniform by area on the torus ((a + b cos v) cos u, (a + b cos v) sin u, b sin v),
/// a = major radius > b = minor radius. The principal curvatures are 1/b along the meridian
/// (∂/∂v) and cos v/(a + b cos v) along the parallel (∂/∂u); |cos v/(a + b cos v)| ≤ 1/(a − b)
/// < 1/b when a > 2b, so then k1 = 1/b with d1 the meridian direction everywhere.
SurfaceSample torus_sample(int count, double major_radius, double minor_radius, unsigned seed);

/// Two w × ℓ rectangles joined along the crease {x = 0, z = 0, |y| ≤ ℓ/2} with external
/// (dihedral) angle α: face normals (±sin α/2, 0, cos α/2), faces along (±cos α/2, 0, −sin α/2)
/// (§7.3.2, Fig. 15). Area-uniform, `count` points.
struct FoldedRectangle {
  Points positions;                 //!< #P by 3
  Eigen::VectorXd crease_distance;  //!< #P: distance in the surface to the crease (= |x|/cos α/2)
  Eigen::VectorXd border_distance;  //!< #P: distance in the surface to the outer border
  Eigen::Vector3d crease_direction = Eigen::Vector3d::UnitY();
};
FoldedRectangle folded_rectangle(int count, double external_angle, double width, double length, unsigned seed);

}  // namespace vcm::testing
