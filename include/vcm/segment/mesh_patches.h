// include/vcm/segment/mesh_patches.h — the ground truth of a segmentation of a sampled mesh: its
// smooth patches, triangles grouped across the edges whose dihedral angle is small (the patches
// of the paper's Fig. 16 on fandisk), carried to the points of a cloud sampled on it.
//
// In: a TriangleMesh and an angle; then points on (or near) the mesh. Out: a patch per triangle,
// then per point its patch, the distance to the nearest patch border and its triangle.
#pragma once

#include "vcm/sample/read_triangle_mesh.h"
#include "vcm/types.h"

namespace vcm {

/// Patches of a mesh: the connected components of the triangles, two triangles being joined when
/// they share an edge (of exactly these two triangles) whose dihedral angle is at most
/// `feature_angle_degrees`. The dihedral angle follows mesh_edges() (sample_mesh.h): vertices
/// at bit-identical positions are merged first, the angle is that between the two normals after
/// flipping one of them if the two triangles traverse the edge in the same direction, and an
/// edge of three or more triangles joins none. Zero-area triangles join nothing.
///
/// @param[in] mesh                   the mesh
/// @param[in] feature_angle_degrees  in [0, 180): the largest angle still inside a patch
/// @return #T labels 0..N−1, numbered in the order of each patch's first triangle
/// @throws std::invalid_argument naming feature_angle_degrees outside [0, 180)
[[nodiscard]] Eigen::VectorXi mesh_patches(const TriangleMesh& mesh, double feature_angle_degrees);

/// Each point's patch and its distance to the patch borders.
struct PointPatches {
  Eigen::VectorXi patches;           //!< #P: the patch of the nearest triangle
  Eigen::VectorXd border_distances;  //!< #P: distance to the nearest edge between two patches (or open border); +inf if none
  Eigen::VectorXi triangles;         //!< #P: the nearest triangle (exact point–triangle distance; ties: the lowest index)
};

/// Carries triangle patches to points: each point takes the patch of its nearest triangle.
///
/// @param[in] mesh              the mesh the patches are of
/// @param[in] triangle_patches  #T labels (mesh_patches)
/// @param[in] points            #P by 3
/// @throws std::invalid_argument naming triangle_patches if its size is not #T
[[nodiscard]] PointPatches point_patches(const TriangleMesh& mesh, const Eigen::VectorXi& triangle_patches, const Points& points);

}  // namespace vcm
