// tests/segment/mesh_patches_test.cpp — smooth patches of meshes whose faces are known (cube,
// icosahedron) and their transfer to points (nearest triangle, distance to the borders by hand).
#include "vcm/segment/mesh_patches.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace vcm {
namespace {

// The cube [−1, 1]³ as 12 triangles, two per face, outward.
TriangleMesh cube_mesh() {
  TriangleMesh mesh;
  mesh.vertices.resize(8, 3);
  for (int v = 0; v < 8; ++v) mesh.vertices.row(v) << (v & 1 ? 1 : -1), (v & 2 ? 1 : -1), (v & 4 ? 1 : -1);
  mesh.triangles.resize(12, 3);
  mesh.triangles << 0, 2, 3, 0, 3, 1,  // z = −1
      4, 5, 7, 4, 7, 6,                // z = +1
      0, 1, 5, 0, 5, 4,                // y = −1
      2, 6, 7, 2, 7, 3,                // y = +1
      0, 4, 6, 0, 6, 2,                // x = −1
      1, 3, 7, 1, 7, 5;                // x = +1
  return mesh;
}

TEST(SegmentMeshPatches, CubeFacesAndIcosahedron) {
  const TriangleMesh cube = cube_mesh();
  const Eigen::VectorXi patches = mesh_patches(cube, 30.0);
  for (int face = 0; face < 6; ++face) {
    EXPECT_EQ(patches[2 * face], face);
    EXPECT_EQ(patches[2 * face + 1], face);
  }
  EXPECT_EQ(mesh_patches(cube, 90.0), Eigen::VectorXi::Zero(12)) << "90° is at most 90°";
  EXPECT_EQ(mesh_patches(cube, 89.9).maxCoeff(), 5);
  // One triangle flipped (inconsistent orientation): the same patches.
  TriangleMesh flipped = cube;
  std::swap(flipped.triangles(3, 1), flipped.triangles(3, 2));
  EXPECT_EQ(mesh_patches(flipped, 30.0), patches);
  EXPECT_THROW((void)mesh_patches(cube, 180.0), std::invalid_argument);

  // The icosahedron: the angle between adjacent face normals is 180° − 138.19° = 41.81°.
  // Vertices: the cyclic permutations of (0, ±1, ±φ); faces: the triples at mutual distance 2.
  TriangleMesh icosahedron;
  icosahedron.vertices.resize(12, 3);
  const double phi = (1 + std::sqrt(5.0)) / 2;
  for (int v = 0; v < 12; ++v) {
    const double a = v & 1 ? -1 : 1, b = v & 2 ? -phi : phi;
    const Eigen::Vector3d p(0, a, b);
    for (int k = 0; k < 3; ++k) icosahedron.vertices(v, (k + v / 4) % 3) = p[k];
  }
  std::vector<Eigen::Vector3i> faces;
  const auto adjacent = [&](int i, int j) { return std::abs((icosahedron.vertices.row(i) - icosahedron.vertices.row(j)).norm() - 2) < 1e-9; };
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j)
      for (int k = j + 1; k < 12; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) faces.emplace_back(i, j, k);  // orientation mixed on purpose
  ASSERT_EQ(faces.size(), 20u);
  icosahedron.triangles.resize(20, 3);
  for (int f = 0; f < 20; ++f) icosahedron.triangles.row(f) = faces[f].transpose();
  EXPECT_EQ(mesh_patches(icosahedron, 41.0).maxCoeff(), 19);
  EXPECT_EQ(mesh_patches(icosahedron, 42.0).maxCoeff(), 0);
}

TEST(SegmentMeshPatches, PointsTakeTheNearestTrianglesPatch) {
  const TriangleMesh cube = cube_mesh();
  const Eigen::VectorXi patches = mesh_patches(cube, 30.0);
  Points points(13, 3);
  for (int t = 0; t < 12; ++t)
    points.row(t) = (cube.vertices.row(cube.triangles(t, 0)) + cube.vertices.row(cube.triangles(t, 1)) +
                     cube.vertices.row(cube.triangles(t, 2))) / 3.0;
  points.row(12) << 0.2, 0.1, 1.5;  // above the face z = +1, 0.5 away
  const PointPatches result = point_patches(cube, patches, points);
  for (int t = 0; t < 12; ++t) {
    EXPECT_EQ(result.triangles[t], t);
    EXPECT_EQ(result.patches[t], patches[t]);
    // a centroid (±1/3, ±1/3) of a face is 2/3 from the two face edges its triangle touches;
    // the diagonal between a face's two triangles is not a border
    EXPECT_NEAR(result.border_distances[t], 2.0 / 3.0, 1e-12);
  }
  EXPECT_EQ(result.patches[12], 1);
  EXPECT_NEAR(result.border_distances[12], std::hypot(0.5, 0.8), 1e-12);  // to the edge x = 1, z = 1
  EXPECT_THROW((void)point_patches(cube, patches.head(5), points), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
