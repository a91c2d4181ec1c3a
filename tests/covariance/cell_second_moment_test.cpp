// tests/covariance/cell_second_moment_test.cpp — cell_second_moment() on thin prisms, against an
// independent integral.
//
// A prism [x0, x1] × [y0, y1] × R along z, cut to the cube [−R, R]³ that ConvexCell starts from, is
// the shape of a surface sample's cell at a large R (long along the normal, a few spacings
// across). Its part in B(0, R) is {|z| ≤ √(R² − x² − y²)}, so each moment is a smooth integral
// over the rectangle: ∫∫ x² · 2ζ, ∫∫ xy · 2ζ, ∫∫ y² · 2ζ and ∫∫ 2ζ³/3, ζ = √(R² − x² − y²) (the
// xz and yz moments vanish by symmetry), taken here by 10 × 10 Gauss–Legendre, exact to rounding
// for an integrand this smooth on a rectangle this small.
#include "vcm/covariance/cell_second_moment.h"
#include "vcm/voronoi/convex_cell.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace vcm {
namespace {

Covariance prism_moment_by_quadrature(double radius, double x0, double x1, double y0, double y1) {
  // Gauss–Legendre on [−1, 1], 10 nodes: the positive half (nodes, weights).
  constexpr std::array<double, 5> nodes{0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                        0.8650633666889845, 0.9739065285171717};
  constexpr std::array<double, 5> weights{0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                          0.1494513491505806, 0.0666713443086881};
  Covariance moment = Covariance::Zero();
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      const double ui = i < 5 ? -nodes[4 - i] : nodes[i - 5], wi = i < 5 ? weights[4 - i] : weights[i - 5];
      const double uj = j < 5 ? -nodes[4 - j] : nodes[j - 5], wj = j < 5 ? weights[4 - j] : weights[j - 5];
      const double x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * ui, y = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * uj;
      const double area_weight = wi * wj * 0.25 * (x1 - x0) * (y1 - y0);
      const double half_height = std::sqrt(radius * radius - x * x - y * y);
      moment(0, 0) += area_weight * x * x * 2.0 * half_height;
      moment(0, 1) += area_weight * x * y * 2.0 * half_height;
      moment(1, 1) += area_weight * y * y * 2.0 * half_height;
      moment(2, 2) += area_weight * 2.0 * half_height * half_height * half_height / 3.0;
    }
  }
  moment(1, 0) = moment(0, 1);
  return moment;
}

Covariance prism_moment(double radius, double x0, double x1, double y0, double y1) {
  ConvexCell cell;
  cell.reset_to_cube(radius);
  const double tolerance = 1e-12 * radius;
  cell.clip(Eigen::Vector3d(1, 0, 0), x1, tolerance);
  cell.clip(Eigen::Vector3d(-1, 0, 0), -x0, tolerance);
  cell.clip(Eigen::Vector3d(0, 1, 0), y1, tolerance);
  cell.clip(Eigen::Vector3d(0, -1, 0), -y0, tolerance);
  return cell_second_moment(cell, radius);
}

// The ball cut by one oblique plane at distance h (the cube's faces lie beyond the ball): slicing
// along the normal, V_nn = π∫_{−R}^{h}(R²−z²) z² dz and, across it, (π/4)∫_{−R}^{h}(R²−z²)² dz.
// The closed form is exact to rounding here (the graded quadrature it replaced was off by 2.5e-10
// at h = 0.3 R, on the face's long edges beyond the disc).
TEST(CellSecondMoment, BallCutByAnObliquePlaneIsExactToRounding) {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (const double radius : {0.2, 1.0, 20.0}) {
    for (const double fraction : {1e-3, 0.3, 0.7, 0.99}) {
      SCOPED_TRACE(::testing::Message() << "R = " << radius << ", h = " << fraction << " R");
      const double h = fraction * radius, R = radius;
      ConvexCell cell;
      cell.reset_to_cube(R);
      cell.clip(normal, h, 1e-12 * R);
      const double along = M_PI * (R * R * h * h * h / 3 - h * h * h * h * h / 5 + 2 * R * R * R * R * R / 15);
      const double across =
          M_PI / 4 * (R * R * R * R * h - 2 * R * R * h * h * h / 3 + h * h * h * h * h / 5 + 8 * R * R * R * R * R / 15);
      const Covariance expected =
          across * (Covariance::Identity() - normal * normal.transpose()) + along * normal * normal.transpose();
      EXPECT_LE((cell_second_moment(cell, R) - expected).norm(), 1e-14 * expected.norm());
    }
  }
}

// R = 20 and a cross-section of 7e-4: the cube's faces z = ±R meet the cell around their foot,
// where the sphere's cap above them is 2e-10 of R deep. The direct form of W(s) − W(0) there
// lost 7 digits (1.5e-7 relative); the factored form leaves 2.6e-12, which the bound keeps.
TEST(CellSecondMoment, ThinPrismAlongAnAxisAtLargeRadius) {
  const double radius = 20.0;
  const Covariance computed = prism_moment(radius, -0.00028, 0.0004, -0.0003, 0.0005);
  const Covariance expected = prism_moment_by_quadrature(radius, -0.00028, 0.0004, -0.0003, 0.0005);
  EXPECT_LE((computed - expected).norm(), 1e-11 * expected.norm()) << computed << "\n\n" << expected;
}

// The same shape at the R of the benchmarks, centred and far off-centre (the site near a corner
// of the cross-section).
TEST(CellSecondMoment, ThinPrismsAtTheBenchmarkRadius) {
  for (const std::array<double, 4> box : {std::array<double, 4>{-0.0015, 0.0016, -0.0014, 0.0013},
                                          std::array<double, 4>{-0.0002, 0.005, -0.0001, 0.0035}}) {
    const Covariance computed = prism_moment(0.2, box[0], box[1], box[2], box[3]);
    const Covariance expected = prism_moment_by_quadrature(0.2, box[0], box[1], box[2], box[3]);
    EXPECT_LE((computed - expected).norm(), 1e-12 * expected.norm()) << computed << "\n\n" << expected;
  }
}


// The cell of the corner (1, 0, 0) among the tetrahedron's corners 0, e1, e2, e3, at R = 1: the
// cube [−1, 1]³ cut by x ≥ −1/2, y − x ≤ 1, z − x ≤ 1. The bisector faces y − x = 1 and z − x = 1
// have their foot on an edge and an edge tangent to their circle (distance h = a = 1/√2 from
// the foot), so rounding decides whether that edge crosses the circle. Moving the vertices by
// 1e-15 once put the whole tangent edge inside the disc: V off by 1%, and no longer symmetric in
// y and z as the cell is. Now the moment stays within the rounding of a crossing that tangent
// (√ε of its scale) for any such move.
TEST(CellSecondMoment, AnEdgeTangentToAFacesCircleIsOutsideTheDisc) {
  ConvexCell cell;
  cell.reset_to_cube(1.0);
  const double tolerance = 1e-12;
  cell.clip(Eigen::Vector3d(-1, 0, 0), 0.5, tolerance);
  cell.clip(Eigen::Vector3d(-1, 1, 0), 1.0, tolerance);
  cell.clip(Eigen::Vector3d(-1, 0, 1), 1.0, tolerance);
  const Covariance exact = cell_second_moment(cell, 1.0);
  EXPECT_NEAR(exact(1, 1), exact(2, 2), 1e-12);
  std::uint64_t state = 7;
  const auto tiny = [&] {  // uniform in [−1e-15, 1e-15], a fixed sequence
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) * 2e-15;
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> vertices = cell.vertices();
    for (Eigen::Vector3d& vertex : vertices) vertex += Eigen::Vector3d(tiny(), tiny(), tiny());
    std::vector<CellFace> faces = cell.faces();
    std::vector<std::uint32_t> loops;
    for (CellFace& face : faces) {
      const std::span<const std::uint32_t> loop = cell.loop(face);
      face.first = static_cast<std::uint32_t>(loops.size());
      loops.insert(loops.end(), loop.begin(), loop.end());
    }
    ConvexCell moved;
    moved.swap_in(vertices, faces, loops);
    const Covariance moment = cell_second_moment(moved, 1.0);
    EXPECT_LT((moment - exact).norm(), 1e-7 * exact.norm()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace vcm
