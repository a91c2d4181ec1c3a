// tests/support/reference_vcm.h — an independent, slow reference for V(p) (eq. 2.1).
//
// Shares no code with src/: the cell is every bisector half-space of every other sample (brute
// force, no kd-tree, no certificate), and the integral is taken by horizontal slices: each slice
// is a convex polygon ∩ disc whose moments follow from Green's theorem (segments and circular
// arcs), and the slices are integrated in z by adaptive Gauss–Kronrod (7/15).
#pragma once

#include "vcm/types.h"

namespace vcm::testing {

/// ∫ over Vor(p) ∩ B(p,R) of (x − p)(x − p)ᵀ dx for p = points.row(site), bit-identical copies of
/// p removed from the cloud, to about `tolerance` relative.
Covariance reference_vcm(const Points& points, Eigen::Index site, double offset_radius,
                         double tolerance = 1e-10);

/// Moments {∫1, ∫x, ∫y, ∫x², ∫xy, ∫y²} of (convex polygon ∩ disc of radius rho at the origin).
/// The polygon is counter-clockwise.
Eigen::Matrix<double, 6, 1> polygon_disc_moments(const std::vector<Eigen::Vector2d>& polygon, double rho);

}  // namespace vcm::testing
