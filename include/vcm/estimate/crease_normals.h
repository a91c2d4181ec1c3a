// include/vcm/estimate/crease_normals.h — the normal of the face a point near a crease lies on.
//
// In: the cloud, its normals (height_fit_curvature's), the edge flags (features()) and r.
// Out: the normals, those of the edge points replaced by a robust plane fit over B(p, r).
// Why: within about r of a crease any average over B(p, r) — the VCM's e1, PCA, a quadric that
// bends over the fold — leans to the crease's bisector. The samples of the face p lies on are
// the majority of B(p, r) unless p is on the crease line, and a plane fitted with Tukey's
// biweight keeps them and gives the far face no weight.
#pragma once

#include "vcm/types.h"

namespace vcm {

/// Options of crease_normals().
struct CreaseNormalOptions {
  int max_fit_points = 512;  //!< as HeightFitOptions::max_fit_points
  int threads = 0;           //!< 0 = all cores; results do not depend on it
};

/// For every point with edge[i] != 0: the plane h = c + a₁u + a₂v fitted to the samples of
/// B(p, r) in the frame of normals.row(i) by iteratively reweighted least squares (Tukey's
/// biweight on the residuals, scale 1.4826 · their median, 5 rounds from the least-squares
/// plane of the 12 nearest samples, which lie on p's own face unless p is within about a spacing
/// of the crease), and its unit normal (n − a₁t₁ − a₂t₂)/√(1 + a₁² + a₂²), on the side of normals.row(i).
/// Other rows, and rows with fewer than 24 samples in B(p, r) or a degenerate fit, keep
/// normals.row(i).
///
/// @param[in] points              #P by 3
/// @param[in] normals             #P by 3 unit normals (the frames)
/// @param[in] edge                #P flags: the rows to refit
/// @param[in] convolution_radius  r > 0
/// @throws std::invalid_argument naming the parameter if sizes differ, r <= 0 or max_fit_points < 3
[[nodiscard]] Points crease_normals(const Points& points, const Points& normals, const Eigen::VectorXi& edge,
                                    double convolution_radius, const CreaseNormalOptions& options = {});

}  // namespace vcm
