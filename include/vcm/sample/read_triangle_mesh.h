// include/vcm/sample/read_triangle_mesh.h — read the triangles of a mesh file (the point-cloud
// reader, read_point_cloud.h, keeps the vertices only).
//
// In: a path whose extension (any case) picks the format. Out: vertices and triangles; polygons
// with more than 3 corners are split into a fan (0, i, i+1).
//   .off  "OFF" header ("COFF", "NOFF", "CNOFF", "STOFF" ... and counts on the header line
//         tolerated), one vertex per line (the first 3 numbers; normals or colours after them are
//         ignored), one face per line "k i1 ... ik [colour]"; '#' starts a comment
//   .ply  ascii / binary_little_endian / binary_big_endian; element "vertex" with x y z, element
//         "face" with a list property "vertex_indices" (or "vertex_index"; else its first list)
//   .stl  binary (recognised by its size, 84 + 50 × triangles bytes, whatever its first bytes) or
//         ASCII ("solid ... facet normal ... outer loop vertex x y z ×3 endloop endfacet");
//         STL has no shared vertices: each triangle brings its own three
#pragma once

#include <Eigen/Core>

#include <string>

namespace vcm {

/// A triangle soup with shared vertices.
struct TriangleMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertices;  //!< #V by 3
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;    //!< #T by 3, rows of vertices
};

/// Reads a triangle mesh, choosing the format by the file's extension.
///
/// @param[in] path  a .off, .ply or .stl file
/// @return #V >= 3 finite vertices and #T >= 1 triangles whose indices are in [0, #V)
/// @throws vcm::InputError with one line naming the file and, where one applies, the line:
///         "m.off: cannot open file (No such file or directory)", "m.off:7: face index 12 out of
///         range (10 vertices)", "m.ply: no 'face' element", "m.stl: truncated binary body",
///         "m.obj: unknown mesh extension '.obj' (accepted: .off .ply .stl)", "m.off: no faces"
[[nodiscard]] TriangleMesh read_triangle_mesh(const std::string& path);

}  // namespace vcm
