// tests/voronoi/convex_cell_test.cpp — ConvexCell against polytopes whose shape is known: the
// cube cut by planes (volume by the divergence theorem, Σ h·area/3, and Euler's V − E + F = 2),
// planes through a vertex or an edge (no change), a repeated plane, and the structural invariants
// the integrator relies on (counter-clockwise loops on their planes, every vertex used).
#include "vcm/voronoi/convex_cell.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <set>
#include <utility>

namespace vcm {
namespace {

// Σ over faces of h · area / 3: the volume of a polytope containing the origin.
double volume(const ConvexCell& cell) {
  double total = 0.0;
  for (const CellFace& face : cell.faces()) {
    const auto loop = cell.loop(face);
    Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < loop.size(); ++i)
      twice_area += cell.vertices()[loop[i]].cross(cell.vertices()[loop[(i + 1) % loop.size()]]);
    total += face.offset * 0.5 * face.normal.dot(twice_area) / 3.0;
  }
  return total;
}

// Every loop lies on its plane and turns counter-clockwise about its normal; every vertex is a
// corner of some face; V − E + F = 2 with each edge shared by exactly two faces.
void expect_valid(const ConvexCell& cell, double tolerance) {
  const auto& vertices = cell.vertices();
  std::vector<int> uses(vertices.size(), 0);
  std::set<std::pair<std::uint32_t, std::uint32_t>> directed_edges;
  for (const CellFace& face : cell.faces()) {
    const auto loop = cell.loop(face);
    ASSERT_GE(loop.size(), 3u);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()], c = loop[(i + 2) % loop.size()];
      ASSERT_LT(a, vertices.size());
      ++uses[a];
      EXPECT_NEAR(face.normal.dot(vertices[a]), face.offset, tolerance);
      EXPECT_GT(face.normal.dot((vertices[b] - vertices[a]).cross(vertices[c] - vertices[b])), 0.0);
      EXPECT_TRUE(directed_edges.insert({a, b}).second) << "edge used twice in one direction";
    }
  }
  for (const auto& [a, b] : directed_edges) EXPECT_TRUE(directed_edges.count({b, a})) << "edge of one face only";
  for (const int count : uses) EXPECT_GE(count, 3);
  const auto vertex_count = static_cast<long>(vertices.size());
  const auto edge_count = static_cast<long>(directed_edges.size() / 2);
  const auto face_count = static_cast<long>(cell.faces().size());
  EXPECT_EQ(vertex_count - edge_count + face_count, 2);
}

constexpr double kTolerance = 1e-12;

TEST(ConvexCell, CubeHasEightCornersAndSixSquares) {
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  EXPECT_EQ(cell.vertices().size(), 8u);
  EXPECT_EQ(cell.faces().size(), 6u);
  EXPECT_NEAR(volume(cell), 8.0, 1e-14);
  expect_valid(cell, kTolerance);
}

TEST(ConvexCell, CornerCutAddsATriangleAndSharesItsVertices) {
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  // x + y + z ≤ 2 cuts the corner (1,1,1): a tetrahedron of legs 1, volume 1/6.
  EXPECT_TRUE(cell.clip(Eigen::Vector3d(1, 1, 1), 2.0, kTolerance));
  EXPECT_EQ(cell.vertices().size(), 10u);  // 7 kept + 3 crossings, each shared by two faces
  EXPECT_EQ(cell.faces().size(), 7u);
  EXPECT_EQ(cell.faces().back().size, 3u);
  EXPECT_NEAR(volume(cell), 8.0 - 1.0 / 6.0, 1e-14);
  expect_valid(cell, kTolerance);
}

TEST(ConvexCell, PlanesThroughAVertexOrAnEdgeChangeNothing) {
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  EXPECT_FALSE(cell.clip(Eigen::Vector3d(1, 1, 1), 3.0, kTolerance));    // touches (1,1,1)
  EXPECT_FALSE(cell.clip(Eigen::Vector3d(1, 1, 0), 2.0, kTolerance));    // touches an edge
  EXPECT_FALSE(cell.clip(Eigen::Vector3d(1, 0, 0), 1.0 + 1e-13, kTolerance));  // a face, within tolerance
  EXPECT_EQ(cell.vertices().size(), 8u);
  EXPECT_EQ(cell.faces().size(), 6u);
}

TEST(ConvexCell, CutThroughTwoCornersMakesNoSliver) {
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  // x + y ≤ 0 passes through the edges at (1,−1,·) and (−1,1,·): half the cube, a triangular
  // prism with 6 corners and 5 faces, no crossing next to a kept corner.
  EXPECT_TRUE(cell.clip(Eigen::Vector3d(1, 1, 0), 0.0, kTolerance));
  EXPECT_EQ(cell.vertices().size(), 6u);
  EXPECT_EQ(cell.faces().size(), 5u);
  EXPECT_NEAR(volume(cell), 4.0, 1e-14);
  expect_valid(cell, kTolerance);
  EXPECT_FALSE(cell.clip(Eigen::Vector3d(1, 1, 0), 0.0, kTolerance));  // the same plane again
  EXPECT_FALSE(cell.clip(Eigen::Vector3d(2, 2, 0), 1e-13, kTolerance));  // within 1000 tolerances of it
  EXPECT_NEAR(volume(cell), 4.0, 1e-14);
}

TEST(ConvexCell, ManyRandomPlanesKeepAValidPolytopeWithTheRightVolume) {
  // Clipped by the tangent planes of a sphere of radius 0.5 at 400 random directions, the cube
  // becomes a polytope between the inscribed ball (π/6) and the sphere's circumscribed shapes.
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  std::srand(7);
  for (int k = 0; k < 400; ++k) {
    Eigen::Vector3d direction = Eigen::Vector3d::Random();
    if (direction.norm() < 1e-3) continue;
    direction.normalize();
    cell.clip(direction, 0.5, kTolerance);
    expect_valid(cell, 1e-12);
  }
  const double ball = 4.0 / 3.0 * M_PI * 0.125;
  EXPECT_GT(volume(cell), ball);
  EXPECT_LT(volume(cell), 1.02 * ball);  // 400 tangent planes: within 2% of the ball
  EXPECT_LE(cell.max_vertex_norm(), 0.5 * 1.2);
}

}  // namespace
}  // namespace vcm
