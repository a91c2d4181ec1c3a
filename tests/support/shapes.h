// tests/support/shapes.h — seeded analytic test clouds.
#pragma once

#include "vcm/types.h"

#include <random>

namespace vcm::testing {

/// `count` points uniform on the sphere of radius `radius` centred at `center`.
Points sphere_points(int count, double radius, unsigned seed, const Eigen::Vector3d& center = Eigen::Vector3d::Zero());

/// `count` points uniform in the cube [−half, half]³.
Points cube_volume_points(int count, double half, unsigned seed);

/// `count` points uniform on the surface of the cube [−half, half]³.
Points cube_surface_points(int count, double half, unsigned seed);

/// A square grid of (side × side) points of spacing `spacing` in the plane z = 0, centred at 0
/// (side odd, so the origin is a grid point).
Points planar_grid(int side, double spacing);

/// The integer points (shift + i, shift + j, shift + k), 0 ≤ i < nx, 0 ≤ j < ny, 0 ≤ k < nz: every
/// squared distance between them is an exact integer, even near shift = 1e6.
Points integer_grid(int nx, int ny, int nz, double shift);

}  // namespace vcm::testing
