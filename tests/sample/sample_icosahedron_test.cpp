// tests/sample/sample_icosahedron_test.cpp — sample_icosahedron against an independently built
// icosahedron: the faces are found here as convex-hull facets of the 12 vertices, not by edge length.
#include "vcm/sample/sample_icosahedron.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace vcm {
namespace {

/// A face of the reference icosahedron: its corners and its plane n·x = offset, |n| = 1.
struct ReferenceFace {
  std::array<Eigen::Vector3d, 3> corners;
  Eigen::Vector3d normal;
  double offset;
};

/// The 12 vertices listed one by one, scaled to the unit sphere, and the hull facets: the vertex
/// triples whose plane leaves all 12 vertices on one side.
std::vector<ReferenceFace> reference_faces() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> vertices = {{0, -1, -phi}, {0, -1, phi}, {0, 1, -phi}, {0, 1, phi},
                                           {-1, -phi, 0}, {-1, phi, 0}, {1, -phi, 0}, {1, phi, 0},
                                           {-phi, 0, -1}, {-phi, 0, 1}, {phi, 0, -1}, {phi, 0, 1}};
  for (Eigen::Vector3d& vertex : vertices) vertex.normalize();
  std::vector<ReferenceFace> faces;
  for (std::size_t a = 0; a < vertices.size(); ++a)
    for (std::size_t b = a + 1; b < vertices.size(); ++b)
      for (std::size_t c = b + 1; c < vertices.size(); ++c) {
        Eigen::Vector3d normal =
            (vertices[b] - vertices[a]).cross(vertices[c] - vertices[a]).normalized();
        double offset = normal.dot(vertices[a]);
        if (offset < 0) {
          normal = -normal;
          offset = -offset;
        }
        bool is_facet = true;
        for (const Eigen::Vector3d& vertex : vertices) is_facet &= normal.dot(vertex) <= offset + 1e-12;
        if (is_facet) faces.push_back({{vertices[a], vertices[b], vertices[c]}, normal, offset});
      }
  return faces;
}

/// Barycentric coordinates of `point` projected on the plane of `face`.
Eigen::Vector3d barycentric(const ReferenceFace& face, const Eigen::Vector3d& point) {
  const Eigen::Vector3d& a = face.corners[0];
  const Eigen::Vector3d ab = face.corners[1] - a, ac = face.corners[2] - a, ap = point - a;
  const double twice_area = ab.cross(ac).dot(face.normal);
  const double beta = ap.cross(ac).dot(face.normal) / twice_area;   // ap × ac = β (ab × ac)
  const double gamma = ab.cross(ap).dot(face.normal) / twice_area;  // ab × ap = γ (ab × ac)
  return {1.0 - beta - gamma, beta, gamma};
}

/// Index of the face whose triangle holds `point` (plane distance and barycentric slack below
/// `tolerance`), or -1.
int containing_face(const std::vector<ReferenceFace>& faces, const Eigen::Vector3d& point,
                    double tolerance) {
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (std::abs(faces[f].normal.dot(point) - faces[f].offset) > tolerance) continue;
    if (barycentric(faces[f], point).minCoeff() >= -tolerance) return static_cast<int>(f);
  }
  return -1;
}

TEST(SampleIcosahedron, ReferenceHasTwentyFaces) {
  const std::vector<ReferenceFace> faces = reference_faces();
  ASSERT_EQ(faces.size(), 20u);
  // Inradius of the unit-circumradius icosahedron: φ²/(√3·√(1+φ²)) ≈ 0.7947.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  for (const ReferenceFace& face : faces)
    EXPECT_NEAR(face.offset, phi * phi / (std::sqrt(3.0) * std::sqrt(1.0 + phi * phi)), 1e-14);
}

TEST(SampleIcosahedron, NoiselessPointsLieOnAFaceTriangle) {
  const std::vector<ReferenceFace> faces = reference_faces();
  const Points points = sample_icosahedron(20000, 7);
  ASSERT_EQ(points.rows(), 20000);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d point = points.row(i).transpose();
    double nearest_plane = std::numeric_limits<double>::infinity();
    for (const ReferenceFace& face : faces)
      nearest_plane = std::min(nearest_plane, std::abs(face.normal.dot(point) - face.offset));
    ASSERT_LT(nearest_plane, 1e-12) << "point " << i;
    ASSERT_GE(containing_face(faces, point, 1e-12), 0) << "point " << i << " is outside every triangle";
    ASSERT_LE(point.norm(), 1.0 + 1e-12);
  }
}

TEST(SampleIcosahedron, SameSeedSamePoints) {
  const Points first = sample_icosahedron(5000, 42, 0.01);
  const Points again = sample_icosahedron(5000, 42, 0.01);
  EXPECT_TRUE((first.array() == again.array()).all());
  const Points other_seed = sample_icosahedron(5000, 43, 0.01);
  EXPECT_FALSE((first.array() == other_seed.array()).all());
  // A longer run starts with the same points (one draw sequence per seed).
  const Points longer = sample_icosahedron(6000, 42, 0.01);
  EXPECT_TRUE((longer.topRows(5000).array() == first.array()).all());
}

// Uniform by area: each face gets 1/20 of the points, and inside a face each of the 4 midpoint
// sub-triangles (equal areas) gets 1/4. With 400k points a face expects 20000 (σ ≈ 138, so 3% is
// 4.3σ) and a sub-triangle 5000. A sampler uniform in (u, v·(1 − u)) instead of the folded square,
// or one weighting the faces unequally, misses these bounds by far. The χ² over the 80
// sub-triangles has 79 degrees of freedom (mean 79, σ ≈ 12.6); 150 is 5.6σ above the mean.
TEST(SampleIcosahedron, CountsPerFaceAndSubTriangleAreUniform) {
  const std::vector<ReferenceFace> faces = reference_faces();
  const std::size_t count = 400000;
  const Points points = sample_icosahedron(count, 2024);
  std::vector<double> face_counts(faces.size(), 0.0), cell_counts(4 * faces.size(), 0.0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d point = points.row(i).transpose();
    const int face = containing_face(faces, point, 1e-12);
    ASSERT_GE(face, 0);
    face_counts[static_cast<std::size_t>(face)] += 1;
    // Sub-triangles: the corner ones where a coordinate exceeds 1/2, else the middle one.
    const Eigen::Vector3d weights = barycentric(faces[static_cast<std::size_t>(face)], point);
    int cell = 3;
    for (int corner = 0; corner < 3; ++corner)
      if (weights[corner] > 0.5) cell = corner;
    cell_counts[4 * static_cast<std::size_t>(face) + static_cast<std::size_t>(cell)] += 1;
  }
  const double face_expected = static_cast<double>(count) / 20.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    SCOPED_TRACE(f);
    EXPECT_NEAR(face_counts[f] / face_expected, 1.0, 0.03);
  }
  const double cell_expected = static_cast<double>(count) / 80.0;
  double chi_square = 0;
  for (const double observed : cell_counts)
    chi_square += (observed - cell_expected) * (observed - cell_expected) / cell_expected;
  EXPECT_LT(chi_square, 150.0);
}

// §7.3.1 noise: a vector uniform in the ball of radius ρ. Its component along a face normal, z/ρ,
// has density (3/4)(1 − t²) on [−1, 1], so E[(z/ρ)²] = 1/5; noise uniform in a cube or on a sphere
// would give 1/3. With ρ = 1e-3 the points within ρ of an edge (≈ 0.7%) barely bias the mean, and
// the standard error over 100k points is ≈ 7e-4.
TEST(SampleIcosahedron, NoiseIsUniformInABall) {
  const std::vector<ReferenceFace> faces = reference_faces();
  const double noise = 1e-3;
  const Points points = sample_icosahedron(100000, 5, noise);
  double squared_sum = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d point = points.row(i).transpose();
    double nearest_plane = std::numeric_limits<double>::infinity();
    for (const ReferenceFace& face : faces)
      nearest_plane = std::min(nearest_plane, std::abs(face.normal.dot(point) - face.offset));
    ASSERT_LE(nearest_plane, noise * (1 + 1e-9));
    ASSERT_LE(point.norm(), 1.0 + noise * (1 + 1e-9));
    squared_sum += (nearest_plane / noise) * (nearest_plane / noise);
  }
  EXPECT_NEAR(squared_sum / static_cast<double>(points.rows()), 0.2, 0.01);
}

TEST(SampleIcosahedron, EmptyAndInvalidArguments) {
  EXPECT_EQ(sample_icosahedron(0, 1).rows(), 0);
  EXPECT_THROW((void)sample_icosahedron(10, 1, -0.1), std::invalid_argument);
  EXPECT_THROW((void)sample_icosahedron(10, 1, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

}  // namespace
}  // namespace vcm
