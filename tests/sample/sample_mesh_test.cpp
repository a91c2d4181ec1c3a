// tests/sample/sample_mesh_test.cpp — read_triangle_mesh (OFF, PLY ascii/binary, STL ascii/binary
// of one cube), mesh_edges (dihedral angles, orientation, borders) and sample_mesh (area-uniform by
// a chi-square test, ground truth against brute force).
#include "vcm/errors.h"
#include "vcm/sample/sample_mesh.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vcm {
namespace {

namespace fs = std::filesystem;
using Vector3 = Eigen::Vector3d;

/// The cube [−1, 1]³: 8 vertices, 12 triangles with outward normals (right-hand rule).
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

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm_mesh_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path path = folder_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }
  fs::path folder_;
};

template <class T>
void append(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);  // little-endian host
}

/// The triangles of a mesh as sorted corner coordinates, for comparing soups with indexed meshes.
std::vector<std::vector<double>> triangle_coordinates(const TriangleMesh& mesh) {
  std::vector<std::vector<double>> result;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    std::vector<double> corners;
    for (int k = 0; k < 3; ++k)
      for (int axis = 0; axis < 3; ++axis) corners.push_back(mesh.vertices(mesh.triangles(t, k), axis));
    result.push_back(corners);
  }
  std::sort(result.begin(), result.end());
  return result;
}

TEST_F(MeshFiles, EveryFormatGivesTheSameTriangles) {
  const TriangleMesh cube = cube_mesh();
  std::ostringstream off, ply, stl;
  off << "OFF\n# a cube, with quads\n8 6 0\n";
  for (int v = 0; v < 8; ++v) off << cube.vertices.row(v) << '\n';
  for (int f = 0; f < 6; ++f)  // quad (a, b, c, d) from triangles (a, b, c), (a, c, d)
    off << "4 " << cube.triangles(2 * f, 0) << ' ' << cube.triangles(2 * f, 1) << ' '
        << cube.triangles(2 * f, 2) << ' ' << cube.triangles(2 * f + 1, 2) << " 255 0 0\n";
  ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 8; ++v) ply << cube.vertices.row(v) << '\n';
  for (int t = 0; t < 12; ++t) ply << "3 " << cube.triangles.row(t) << '\n';
  std::string binary_ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nelement face 12\nproperty uchar flags\n"
      "property list uchar uint vertex_index\nend_header\n";
  for (int v = 0; v < 8; ++v) {
    for (int axis = 0; axis < 3; ++axis) append<double>(binary_ply, cube.vertices(v, axis));
    append<std::uint8_t>(binary_ply, 7);
  }
  for (int t = 0; t < 12; ++t) {
    append<std::uint8_t>(binary_ply, 1);
    append<std::uint8_t>(binary_ply, 3);
    for (int k = 0; k < 3; ++k) append<std::uint32_t>(binary_ply, static_cast<std::uint32_t>(cube.triangles(t, k)));
  }
  stl << "solid cube\n";
  std::string binary_stl(80, ' ');
  append<std::uint32_t>(binary_stl, 12);
  for (int t = 0; t < 12; ++t) {
    stl << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) append<float>(binary_stl, 0.0f);
    for (int k = 0; k < 3; ++k) {
      stl << "   vertex " << cube.vertices.row(cube.triangles(t, k)) << '\n';
      for (int axis = 0; axis < 3; ++axis)
        append<float>(binary_stl, static_cast<float>(cube.vertices(cube.triangles(t, k), axis)));
    }
    append<std::uint16_t>(binary_stl, 0);
    stl << "  endloop\n endfacet\n";
  }
  stl << "endsolid cube\n";

  const auto expected = triangle_coordinates(cube);
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"cube.off", off.str()}, {"cube.ply", ply.str()}, {"binary.PLY", binary_ply},
           {"cube.stl", stl.str()}, {"binary.stl", binary_stl}}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = read_triangle_mesh(write(name, bytes));
    EXPECT_EQ(mesh.triangles.rows(), 12);
    EXPECT_EQ(triangle_coordinates(mesh), expected);
    if (name.find("stl") == std::string::npos) EXPECT_EQ(mesh.vertices, cube.vertices);
    // The STL soup has 36 vertices; welding makes its edges those of the cube.
    EXPECT_EQ(mesh_edges(mesh, 30.0).sharp.size(), 12u);
  }
}

TEST_F(MeshFiles, BadFilesNameTheFileAndLine) {
  const auto message = [&](const std::string& path) -> std::string {
    try {
      (void)read_triangle_mesh(path);
    } catch (const InputError& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_NE(message((folder_ / "missing.off").string()).find("cannot open"), std::string::npos);
  const std::string range = message(write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"));
  EXPECT_NE(range.find("range.off:6: face index 3"), std::string::npos) << range;
  EXPECT_NE(message(write("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n")).find("truncated"), std::string::npos);
  EXPECT_NE(message(write("points.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                        "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n"))
                .find("no 'face' element"),
            std::string::npos);
  EXPECT_NE(message(write("mesh.obj", "v 0 0 0\n")).find("unknown mesh extension"), std::string::npos);
  EXPECT_NE(message(write("empty.stl", "solid x\nendsolid x\n")).find("fewer than 3 vertices"), std::string::npos);
}

TEST(MeshEdges, CubeEdgesOrientationAndBorder) {
  TriangleMesh cube = cube_mesh();
  MeshEdges edges = mesh_edges(cube, 30.0);
  EXPECT_EQ(edges.sharp.size(), 12u);  // the 6 face diagonals are flat
  EXPECT_TRUE(edges.boundary.empty());
  for (const LineSegment& edge : edges.sharp) EXPECT_NEAR((edge.end - edge.start).norm(), 2.0, 1e-15);
  EXPECT_EQ(mesh_edges(cube, 89.0).sharp.size(), 12u);
  EXPECT_EQ(mesh_edges(cube, 91.0).sharp.size(), 0u);  // 90° dihedral angles
  std::swap(cube.triangles(4, 1), cube.triangles(4, 2));  // one triangle inconsistently oriented
  EXPECT_EQ(mesh_edges(cube, 30.0).sharp.size(), 12u);
  // Open box: without the top (z = +1), its 4 sides become the border and stop being sharp.
  TriangleMesh box = cube_mesh();
  box.triangles.middleRows(2, 8) = cube_mesh().triangles.bottomRows(8).eval();
  box.triangles.conservativeResize(10, 3);
  edges = mesh_edges(box, 30.0);
  EXPECT_EQ(edges.boundary.size(), 4u);
  EXPECT_EQ(edges.sharp.size(), 8u);
  for (const LineSegment& edge : edges.boundary) {
    EXPECT_EQ(edge.start.z(), 1.0);
    EXPECT_EQ(edge.end.z(), 1.0);
  }
}

TEST(SampleMesh, TwoUnequalTrianglesAreSampledUniformlyByArea) {
  // Areas 0.5 and 2.5; each triangle split into its 4 midpoint sub-triangles (equal areas): 8
  // bins, expected counts ∝ area. χ² with 7 degrees of freedom, 0.1% critical value 24.32.
  TriangleMesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 3, 0;
  mesh.triangles.resize(2, 3);
  mesh.triangles << 0, 1, 2, 1, 3, 2;
  const int count = 60000;
  const GroundTruthSample sample = sample_mesh(mesh, count, {.seed = 12});
  const double areas[2] = {0.5, 2.5};
  std::vector<int> bins(8, 0);
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Vector2d p(sample.positions(i, 0), sample.positions(i, 1));
    ASSERT_EQ(sample.positions(i, 2), 0.0);
    bool found = false;
    for (int t = 0; t < 2 && !found; ++t) {
      const Eigen::Vector2d a = mesh.vertices.row(mesh.triangles(t, 0)).head<2>().transpose();
      const Eigen::Vector2d b = mesh.vertices.row(mesh.triangles(t, 1)).head<2>().transpose();
      const Eigen::Vector2d c = mesh.vertices.row(mesh.triangles(t, 2)).head<2>().transpose();
      Eigen::Matrix2d frame;
      frame << b - a, c - a;
      const Eigen::Vector2d uv = frame.inverse() * (p - a);
      const double lambda[3] = {1 - uv[0] - uv[1], uv[0], uv[1]};
      if (std::min({lambda[0], lambda[1], lambda[2]}) < -1e-12) continue;
      found = true;
      int sub = 3;  // the middle sub-triangle unless one barycentric exceeds 1/2
      for (int k = 0; k < 3; ++k)
        if (lambda[k] > 0.5) sub = k;
      ++bins[static_cast<std::size_t>(4 * t + sub)];
      EXPECT_EQ(sample.normals.row(i), Eigen::RowVector3d(0, 0, 1));
    }
    ASSERT_TRUE(found) << "point " << i << " is on no triangle";
  }
  double chi_square = 0;
  for (int bin = 0; bin < 8; ++bin) {
    const double expected = count * areas[bin / 4] / 4 / 3.0;
    chi_square += std::pow(bins[static_cast<std::size_t>(bin)] - expected, 2) / expected;
  }
  EXPECT_LT(chi_square, 24.32);
  EXPECT_TRUE(std::isnan(sample.curvatures(0, 0)));  // no curvature truth on a mesh
}

TEST(SampleMesh, GroundTruthOnAnOpenBox) {
  TriangleMesh box = cube_mesh();
  box.triangles.middleRows(2, 8) = cube_mesh().triangles.bottomRows(8).eval();
  box.triangles.conservativeResize(10, 3);
  const GroundTruthSample sample = sample_mesh(box, 3000, {.noise = 0.0, .seed = 3});
  EXPECT_EQ(sample.sharp_edges.size(), 8u);
  for (Eigen::Index i = 0; i < sample.positions.rows(); ++i) {
    const Vector3 p = sample.positions.row(i).transpose();
    Eigen::Index axis;
    ASSERT_EQ(p.cwiseAbs().maxCoeff(&axis), 1.0);
    ASSERT_FALSE(axis == 2 && p.z() > 0);  // no top
    EXPECT_EQ(sample.normals.row(i).transpose(), Vector3::Unit(axis) * p[axis]);
    // Brute force: the sharp edges are the 8 cube edges not on z = +1, the border the 4 on it.
    double sharp = 1e9, border = 1e9;
    for (int along = 0; along < 3; ++along)
      for (const double a : {-1.0, 1.0})
        for (const double b : {-1.0, 1.0}) {
          Vector3 corner;
          corner[(along + 1) % 3] = a;
          corner[(along + 2) % 3] = b;
          corner[along] = std::clamp(p[along], -1.0, 1.0);
          const double distance = (p - corner).norm();
          const bool on_top = along != 2 && corner.z() == 1.0;
          (on_top ? border : sharp) = std::min(on_top ? border : sharp, distance);
        }
    EXPECT_NEAR(sample.feature_distances(i), sharp, 1e-12);
    EXPECT_NEAR(sample.boundary_distances(i), border, 1e-12);
  }
  EXPECT_THROW((void)sample_mesh(box, 10, {.band_count = 5}), std::invalid_argument);
  TriangleMesh flat = box;
  flat.vertices.setZero();
  EXPECT_THROW((void)sample_mesh(flat, 10), InputError);
}

}  // namespace
}  // namespace vcm
