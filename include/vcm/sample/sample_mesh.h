// include/vcm/sample/sample_mesh.h — seeded, area-uniform samples of a triangle mesh with ground
// truth: face normal, distance to the nearest sharp edge (dihedral angle above a threshold) and
// its direction, distance to the open border.
#pragma once

#include "vcm/sample/read_triangle_mesh.h"
#include "vcm/sample/sample_shapes.h"

#include <cstddef>
#include <vector>

namespace vcm {

/// The sharp edges and the open border of a mesh.
struct MeshEdges {
  std::vector<LineSegment> sharp;     //!< edges whose dihedral angle exceeds the threshold
  std::vector<LineSegment> boundary;  //!< edges with exactly one triangle
};

/// Classifies the edges of a mesh. Vertices at bit-identical positions are merged first (STL);
/// zero-area triangles are ignored. The dihedral angle of an edge shared by two triangles is the
/// angle between their normals, after flipping one normal if the two triangles traverse the edge
/// in the same direction (inconsistent orientation): 0° when flat, 90° on a cube. An edge shared
/// by three or more triangles (non-manifold) is counted as sharp.
///
/// @param[in] mesh                   the mesh
/// @param[in] feature_angle_degrees  threshold in [0, 180): sharp when the angle is greater
/// @throws std::invalid_argument naming feature_angle_degrees when outside [0, 180)
[[nodiscard]] MeshEdges mesh_edges(const TriangleMesh& mesh, double feature_angle_degrees);

/// `count` points uniform by area on the mesh (a triangle with probability ∝ its area, then a
/// uniform point inside it), moved by noise uniform in the ball of radius options.noise.
/// Ground truth as in sample_shape(), with: normals = the triangle's unit normal (right-hand
/// rule on its vertex order); curvatures and directions NaN (the faces are flat, so the mesh's own
/// curvature is 0 on faces and concentrated on edges; it is no truth for the surface the mesh
/// approximates); sharp_edges = mesh_edges(mesh, options.feature_angle_degrees).sharp;
/// boundary_distances = Euclidean distance from the surface point to the open border.
/// options.band_count must be 0 (a mesh has no parameter square).
///
/// @throws std::invalid_argument naming the option for bad noise / feature angle / band
/// @throws vcm::InputError "mesh has no triangle of positive area" when the total area is 0
[[nodiscard]] GroundTruthSample sample_mesh(const TriangleMesh& mesh, std::size_t count,
                                            const SampleOptions& options = {});

}  // namespace vcm
