// tests/covariance/voronoi_covariance_test.cpp — compute_vcm against closed forms and the
// independent slicing reference (tests/support/reference_vcm.h).
#include "vcm/covariance/voronoi_covariance.h"

#include "support/reference_vcm.h"
#include "support/shapes.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace vcm {
namespace {

double relative_error(const Covariance& value, const Covariance& expected) {
  return (value - expected).norm() / expected.norm();
}

// Four points more than 2√3·R apart: each cell ∩ ball is the whole ball, V = (4π/15) R⁵ I.
TEST(VoronoiCovariance, IsolatedPointIsBallMoment) {
  const double R = 0.7;
  Points points(4, 3);
  points << 0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10;
  const CovarianceList vcm = compute_vcm(points, R);
  const Covariance expected = (4.0 * M_PI / 15.0) * std::pow(R, 5) * Covariance::Identity();
  for (const Covariance& v : vcm) EXPECT_LT(relative_error(v, expected), 1e-12);
}

// Two points at distance δ < 2R (the others far away): each gets the ball cut by the bisector at
// h = δ/2. Slicing along the axis: ∫ z² = π∫_{−R}^{h}(R²−z²) z² dz, ∫ x² = (π/4)∫_{−R}^{h}(R²−z²)² dz.
TEST(VoronoiCovariance, TwoPointsGiveCutBalls) {
  const double R = 1.0;
  for (const double delta : {0.1, 0.9, 1.7}) {
    SCOPED_TRACE(delta);
    Points points(4, 3);
    points << 0, 0, 0, 0, 0, delta, 50, 0, 0, 0, 50, 0;
    const CovarianceList vcm = compute_vcm(points, R);
    const double h = delta / 2;
    const auto axial = [&](double z) { return M_PI * (R * R * z * z * z / 3 - z * z * z * z * z / 5); };
    const auto lateral = [&](double z) {
      return M_PI / 4 * (R * R * R * R * z - 2 * R * R * z * z * z / 3 + z * z * z * z * z / 5);
    };
    Covariance lower = Covariance::Zero();  // the point at the origin keeps z ≤ h
    lower(0, 0) = lower(1, 1) = lateral(h) - lateral(-R);
    lower(2, 2) = axial(h) - axial(-R);
    EXPECT_LT(relative_error(vcm[0], lower), 1e-10);
    EXPECT_LT(relative_error(vcm[1], lower), 1e-10);  // by symmetry, centred at its own site
  }
}

// A point of a dense square grid far from the border: its cell is the prism [−δ/2, δ/2]² × ℝ, so
// V = ∫∫_square (x x-moment of the chord) — integrated here by a tensor Gauss rule in (x, y):
//   V_zz = ∫∫ (2/3)(R² − ρ²)^{3/2},  V_xx = ∫∫ x² · 2(R² − ρ²)^{1/2}.
TEST(VoronoiCovariance, PlanarGridPointIsPrismBallMoment) {
  const double spacing = 0.05, R = 0.3;
  const Points grid = testing::planar_grid(31, spacing);
  const CovarianceList vcm = compute_vcm(grid, R);
  const int nodes = 20;
  const double x[] = {0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
                      0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
                      0.9639719272779138, 0.9931285991850949};
  const double w[] = {0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
                      0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
                      0.0406014298003869, 0.0176140071391521};
  Covariance expected = Covariance::Zero();
  for (int i = 0; i < nodes; ++i) {
    for (int j = 0; j < nodes; ++j) {
      const double u = (i < 10 ? -x[9 - i] : x[i - 10]) * spacing / 2;
      const double v = (j < 10 ? -x[9 - j] : x[j - 10]) * spacing / 2;
      const double weight = (i < 10 ? w[9 - i] : w[i - 10]) * (j < 10 ? w[9 - j] : w[j - 10]) * spacing * spacing / 4;
      const double chord = std::sqrt(R * R - u * u - v * v);
      expected(0, 0) += weight * u * u * 2 * chord;
      expected(1, 1) += weight * v * v * 2 * chord;
      expected(0, 1) += weight * u * v * 2 * chord;
      expected(2, 2) += weight * 2.0 / 3.0 * chord * chord * chord;
    }
  }
  expected(1, 0) = expected(0, 1);
  const Eigen::Index centre = (31 * 31) / 2;
  EXPECT_LT(relative_error(vcm[centre], expected), 1e-10);
}

constexpr CellMethod kMethods[] = {CellMethod::Delaunay, CellMethod::Certified};

void expect_matches_reference(const Points& points, double R, const char* label) {
  SCOPED_TRACE(label);
  for (const CellMethod method : kMethods) {
  SCOPED_TRACE(method == CellMethod::Delaunay ? "delaunay" : "certified");
  const CovarianceList vcm = compute_vcm(points, R, {.cell_method = method});
  double worst = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Covariance reference = testing::reference_vcm(points, i, R);
    const double error = relative_error(vcm[i], reference);
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-6) << "point " << i;
  }
  std::printf("[reference] %-18s %-9s worst relative error %.2e over %lld points\n", label,
              method == CellMethod::Delaunay ? "delaunay" : "certified", worst, static_cast<long long>(points.rows()));
  }
}

TEST(VoronoiCovariance, MatchesReferenceInCube) {
  expect_matches_reference(testing::cube_volume_points(60, 1.0, 7), 0.6, "cube_volume_R0.6");
  expect_matches_reference(testing::cube_volume_points(40, 1.0, 8), 5.0, "cube_volume_R5");
}

TEST(VoronoiCovariance, MatchesReferenceOnSphere) {
  expect_matches_reference(testing::sphere_points(80, 1.0, 11), 0.5, "sphere_R0.5");
  expect_matches_reference(testing::sphere_points(50, 1.0, 12), 3.0, "sphere_R3");
}

TEST(VoronoiCovariance, MatchesReferenceOnCubeSurfaceWithDuplicates) {
  Points points = testing::cube_surface_points(70, 1.0, 13);
  Points with_copies(points.rows() + 5, 3);
  with_copies << points, points.topRows(5);
  for (const CellMethod method : kMethods) {
  const CovarianceList vcm = compute_vcm(with_copies, 0.8, {.cell_method = method});
  for (Eigen::Index i = 0; i < with_copies.rows(); ++i) {
    SCOPED_TRACE(i);
    // A site given twice: the reference (copies removed) splits equally between the two copies.
    const double copies = (i < 5 || i >= points.rows()) ? 2.0 : 1.0;
    const Covariance reference = testing::reference_vcm(with_copies, i, 0.8) / copies;
    EXPECT_LT(relative_error(vcm[i], reference), 1e-6);
  }
  }
}

// Near-duplicates: copies moved by 1e-11 and 1e-6. The triangulation perturbs each site by 1e-9
// of its nearest-neighbour distance (delaunay_neighbors.h), so the bisector of a close pair keeps
// its direction; a perturbation of fixed size would turn it at random and lose neighbours.
TEST(VoronoiCovariance, MatchesReferenceWithNearDuplicates) {
  const Points points = testing::cube_surface_points(70, 1.0, 14);
  Points near_copies(points.rows() + 10, 3);
  near_copies << points, points.topRows(10);
  for (Eigen::Index k = 0; k < 10; ++k)
    near_copies.row(points.rows() + k) += (k < 5 ? 1e-11 : 1e-6) * Eigen::RowVector3d(1.0, -2.0, 1.5);
  expect_matches_reference(near_copies, 0.8, "near_duplicates");
}

// The two cell constructions are independent (global triangulation vs. local certificate) and
// must give the same cells, here on clouds too large for the slow reference.
TEST(VoronoiCovariance, DelaunayAndCertifiedCellsAgree) {
  const Points clouds[] = {testing::sphere_points(3000, 1.0, 31), testing::cube_surface_points(3000, 1.0, 32),
                           testing::cube_volume_points(2000, 1.0, 33), testing::planar_grid(41, 0.02)};
  for (const Points& points : clouds) {
    for (const double R : {0.05, 0.3, 3.0}) {
      SCOPED_TRACE(R);
      const CovarianceList delaunay = compute_vcm(points, R, {.cell_method = CellMethod::Delaunay});
      const CovarianceList certified = compute_vcm(points, R, {.cell_method = CellMethod::Certified});
      for (std::size_t i = 0; i < delaunay.size(); ++i)
        ASSERT_LT(relative_error(delaunay[i], certified[i]), 1e-9) << i;
    }
  }
}

TEST(VoronoiCovariance, TranslationFarFromOriginChangesNothing) {
  const Points points = testing::sphere_points(400, 1.0, 21);
  Points far = points;
  far.rowwise() += Eigen::RowVector3d(1e6, -2e6, 3e6);
  for (const CellMethod method : kMethods) {
    const CovarianceList near_vcm = compute_vcm(points, 0.4, {.cell_method = method});
    const CovarianceList far_vcm = compute_vcm(far, 0.4, {.cell_method = method});
    for (std::size_t i = 0; i < near_vcm.size(); ++i) EXPECT_LT(relative_error(far_vcm[i], near_vcm[i]), 1e-6) << i;
  }
}

TEST(VoronoiCovariance, ThreadCountDoesNotChangeResults) {
  const Points points = testing::sphere_points(2000, 1.0, 5);
  const CovarianceList one = compute_vcm(points, 0.3, {.threads = 1});
  const CovarianceList many = compute_vcm(points, 0.3, {.threads = 4});
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], many[i]) << i;  // per-point work: bit-identical
}

TEST(VoronoiCovariance, RejectsBadParameters) {
  const Points points = testing::sphere_points(10, 1.0, 5);
  EXPECT_THROW((void)compute_vcm(points, 0.0), std::invalid_argument);
  EXPECT_THROW((void)compute_vcm(points, -1.0), std::invalid_argument);
  EXPECT_THROW((void)compute_vcm(points.topRows(3), 1.0), std::invalid_argument);
  Points bad = points;
  bad(2, 1) = std::nan("");
  EXPECT_THROW((void)compute_vcm(bad, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vcm

namespace vcm {
namespace {

// Degenerate clouds: every matrix finite and PSD, both cell methods agree, and the sum over the
// cloud never exceeds the union of the balls (≤ #sites · (4π/15) R⁵ in trace terms).
TEST(VoronoiCovariance, DegenerateCloudsGiveFiniteAgreeingMatrices) {
  const double R = 0.5;
  std::vector<std::pair<const char*, Points>> clouds;
  Points collinear(12, 3);
  for (int i = 0; i < 12; ++i) collinear.row(i) << 0.1 * i, 0.2 * i, -0.05 * i;
  clouds.emplace_back("collinear", collinear);
  Points coplanar = testing::cube_volume_points(60, 1.0, 41);
  coplanar.col(2).setConstant(0.25);
  clouds.emplace_back("coplanar", coplanar);
  Points cospherical(14, 3);  // cube corners and octahedron vertices, all at distance √3 or... scaled to 1
  int row = 0;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) cospherical.row(row++) = Eigen::RowVector3d(sx, sy, sz) / std::sqrt(3.0);
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      Eigen::RowVector3d v = Eigen::RowVector3d::Zero();
      v[axis] = sign;
      cospherical.row(row++) = v;
    }
  clouds.emplace_back("cospherical", cospherical);
  Points copies(6, 3);
  copies << 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.3, 0, 0, 0.3, 0, 0;
  clouds.emplace_back("four copies and a pair", copies);
  for (const auto& [name, points] : clouds) {
    SCOPED_TRACE(name);
    const CovarianceList delaunay = compute_vcm(points, R, {.cell_method = CellMethod::Delaunay});
    const CovarianceList certified = compute_vcm(points, R, {.cell_method = CellMethod::Certified});
    double total_trace = 0.0;
    for (std::size_t i = 0; i < delaunay.size(); ++i) {
      ASSERT_TRUE(delaunay[i].allFinite()) << i;
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Covariance>(delaunay[i]).eigenvalues().minCoeff(), -1e-12 * delaunay[i].norm());
      EXPECT_LT(relative_error(delaunay[i], certified[i]), 1e-9) << i;
      total_trace += delaunay[i].trace();
    }
    EXPECT_LE(total_trace, static_cast<double>(points.rows()) * (4.0 * M_PI / 5.0) * std::pow(R, 5) * (1 + 1e-12));
  }
  // Copies split one site: the four copies at the origin share the cell of one point.
  const CovarianceList shared = compute_vcm(copies, R);
  EXPECT_LT(relative_error(4.0 * shared[0], testing::reference_vcm(copies, 0, R)), 1e-6);
  EXPECT_EQ(shared[0], shared[3]);
}

}  // namespace
}  // namespace vcm

namespace vcm {
namespace {

// §3.3: V(p) depends only on the samples within 2R of p, so a tile processed with a 2R halo gives
// the same matrices as the whole cloud (the cells differ outside B(p,R) only: same integral,
// another floating-point path). This is what tiled / out-of-core runs rely on.
TEST(VoronoiCovariance, TileWithTwoRHaloMatchesWholeCloud) {
  const Points cloud = testing::sphere_points(6000, 1.0, 77);
  const double R = 0.15;
  const CovarianceList whole = compute_vcm(cloud, R);
  std::vector<Eigen::Index> tile, with_halo;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (cloud(i, 0) < 0.0) tile.push_back(i);
    if (cloud(i, 0) < 2.0 * R) with_halo.push_back(i);
  }
  Points halo_cloud(static_cast<Eigen::Index>(with_halo.size()), 3);
  for (std::size_t k = 0; k < with_halo.size(); ++k) halo_cloud.row(static_cast<Eigen::Index>(k)) = cloud.row(with_halo[k]);
  const CovarianceList local = compute_vcm(halo_cloud, R);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < with_halo.size(); ++k) {
    if (cloud(with_halo[k], 0) >= 0.0) continue;  // halo points themselves may differ
    ASSERT_LT(relative_error(local[k], whole[static_cast<std::size_t>(with_halo[k])]), 1e-10) << with_halo[k];
    ++checked;
  }
  EXPECT_EQ(checked, tile.size());
}

}  // namespace
}  // namespace vcm
