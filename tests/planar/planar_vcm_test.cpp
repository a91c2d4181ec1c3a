// tests/planar/planar_vcm_test.cpp — the exact planar VCM against closed forms and an independent
// polar quadrature (the cell as the intersection of all bisector half-planes, no Delaunay, no
// clipping; ∫ ωωᵀ min(ρ(θ),R)⁴/4 dθ by adaptive Simpson).
#include "vcm/planar/planar_vcm.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

// Half-planes {x : normal·x ≤ offset} with offset > 0 (the origin strictly inside).
struct HalfPlane {
  Eigen::Vector2d normal;
  double offset;
};

// ρ(θ): distance from 0 to the boundary of the intersection of the half-planes along θ.
double exit_distance(const std::vector<HalfPlane>& planes, const Eigen::Vector2d& omega) {
  double rho = std::numeric_limits<double>::infinity();
  for (const HalfPlane& plane : planes) {
    const double along = plane.normal.dot(omega);
    if (along > 0.0) rho = std::min(rho, plane.offset / along);
  }
  return rho;
}

// Adaptive Simpson of a 3-vector function on [a, b] (absolute tolerance per component).
using Vector3 = Eigen::Vector3d;
Vector3 adaptive_simpson(const std::function<Vector3(double)>& f, double a, double b, double tolerance) {
  std::function<Vector3(double, double, const Vector3&, const Vector3&, const Vector3&, double, int)> step =
      [&](double lo, double hi, const Vector3& flo, const Vector3& fmid, const Vector3& fhi, double tol, int depth) -> Vector3 {
    const double mid = 0.5 * (lo + hi);
    const Vector3 fl = f(0.5 * (lo + mid)), fr = f(0.5 * (mid + hi));
    const Vector3 whole = (hi - lo) / 6.0 * (flo + 4.0 * fmid + fhi);
    const Vector3 left = (mid - lo) / 6.0 * (flo + 4.0 * fl + fmid);
    const Vector3 right = (hi - mid) / 6.0 * (fmid + 4.0 * fr + fhi);
    const Vector3 error = left + right - whole;
    if (depth > 45 || error.cwiseAbs().maxCoeff() <= 15.0 * tol) return left + right + error / 15.0;
    return step(lo, mid, flo, fl, fmid, 0.5 * tol, depth + 1) + step(mid, hi, fmid, fr, fhi, 0.5 * tol, depth + 1);
  };
  // Start from 64 panels so that no feature is missed by the first samples.
  Vector3 total = Vector3::Zero();
  const int panels = 64;
  for (int k = 0; k < panels; ++k) {
    const double lo = a + (b - a) * k / panels, hi = a + (b - a) * (k + 1) / panels;
    total += step(lo, hi, f(lo), f(0.5 * (lo + hi)), f(hi), tolerance / panels, 0);
  }
  return total;
}

// Reference ∫_{∩ half-planes ∩ B(0,R)} x xᵀ dx = ∫ ωωᵀ min(ρ(θ),R)⁴/4 dθ.
Eigen::Matrix2d reference_moment(const std::vector<HalfPlane>& planes, double radius) {
  const auto integrand = [&](double theta) {
    const Eigen::Vector2d omega(std::cos(theta), std::sin(theta));
    const double t = std::min(exit_distance(planes, omega), radius);
    const double w = t * t * t * t / 4.0;
    return Vector3(w * omega.x() * omega.x(), w * omega.x() * omega.y(), w * omega.y() * omega.y());
  };
  const Vector3 m = adaptive_simpson(integrand, 0.0, 2.0 * kPi, 1e-14 * std::pow(radius, 4));
  Eigen::Matrix2d result;
  result << m[0], m[1], m[1], m[2];
  return result;
}

// The polygon of the half-planes (all vertices, counter-clockwise), by brute force: every pairwise
// intersection that satisfies all constraints, sorted by angle. Independent of planar_vcm's clip.
Points2 polygon_of(const std::vector<HalfPlane>& planes) {
  std::vector<Eigen::Vector2d> vertices;
  for (std::size_t i = 0; i < planes.size(); ++i)
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      Eigen::Matrix2d a;
      a << planes[i].normal.transpose(), planes[j].normal.transpose();
      if (std::abs(a.determinant()) < 1e-12) continue;
      const Eigen::Vector2d x = a.inverse() * Eigen::Vector2d(planes[i].offset, planes[j].offset);
      bool inside = true;
      for (const HalfPlane& plane : planes) inside = inside && plane.normal.dot(x) <= plane.offset + 1e-12;
      if (inside) vertices.push_back(x);
    }
  std::sort(vertices.begin(), vertices.end(), [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return std::atan2(u.y(), u.x()) < std::atan2(v.y(), v.x());
  });
  Points2 polygon(static_cast<Eigen::Index>(vertices.size()), 2);
  for (std::size_t k = 0; k < vertices.size(); ++k) polygon.row(static_cast<Eigen::Index>(k)) = vertices[k].transpose();
  return polygon;
}

double relative_difference(const Eigen::Matrix2d& a, const Eigen::Matrix2d& b) { return (a - b).norm() / b.norm(); }

TEST(PlanarVcm, IsolatedPointIsDiscMoment) {
  // ∫_{B(0,R)} x xᵀ = (πR⁴/4) I; points farther apart than 2R do not see each other.
  const double radius = 0.7;
  Points2 points(3, 2);
  points << 0.0, 0.0, 1.5, 0.0, 10.0, -3.0;
  const CovarianceList2 vcm = planar_vcm(points, radius);
  for (const Eigen::Matrix2d& v : vcm)
    EXPECT_LT(relative_difference(v, kPi * std::pow(radius, 4) / 4.0 * Eigen::Matrix2d::Identity()), 1e-14);
  const CovarianceList2 single = planar_vcm(points.topRows(1), radius);
  EXPECT_LT(relative_difference(single[0], kPi * std::pow(radius, 4) / 4.0 * Eigen::Matrix2d::Identity()), 1e-14);
}

TEST(PlanarVcm, TwoPointsGiveHalfDiscsBeyondTheirBisector) {
  // Two points at distance 2h < 2R: each cell is the disc cut by the line at distance h. Closed
  // form of the segment {x ≥ h} of the disc: ∫x² = (R⁴/4)(φ − sin 4φ/4)/2 ... via the reference.
  const double radius = 1.0, half = 0.3;
  Points2 points(2, 2);
  points << -half, 0.0, half, 0.0;
  const CovarianceList2 vcm = planar_vcm(points, radius);
  const std::vector<HalfPlane> planes = {{Eigen::Vector2d(1.0, 0.0), half}};
  const Eigen::Matrix2d expected = reference_moment(planes, radius);
  EXPECT_LT(relative_difference(vcm[0], expected), 1e-10);
  EXPECT_LT(relative_difference(vcm[1], expected), 1e-10);
  // Independent closed form of Vyy for the part x ≤ h: ∫_{-R}^{h} 2(R² − x²)^{3/2}/3 dx.
  const auto primitive = [&](double x) {
    // ∫ (R² − x²)^{3/2} dx = x(5R² − 2x²)√(R² − x²)/8 + 3R⁴ asin(x/R)/8
    return x * (5 * radius * radius - 2 * x * x) * std::sqrt(radius * radius - x * x) / 8.0 +
           3.0 * std::pow(radius, 4) * std::asin(x / radius) / 8.0;
  };
  EXPECT_NEAR(vcm[0](1, 1), 2.0 / 3.0 * (primitive(half) - primitive(-radius)), 1e-13);
}

TEST(PlanarPolygonDisc, MatchesPolarQuadratureOnRandomPolygons) {
  std::mt19937 random(42);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi), offset(0.05, 1.0), radius_of(0.02, 2.0);
  int cases_with_both = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    std::vector<HalfPlane> planes;
    const int count = 3 + trial % 7;
    for (int k = 0; k < count; ++k) {
      const double a = angle(random);
      planes.push_back({Eigen::Vector2d(std::cos(a), std::sin(a)), offset(random)});
    }
    // Bound the polygon by a large square so that it is a polygon even when the normals do not span.
    for (int k = 0; k < 4; ++k) planes.push_back({Eigen::Vector2d(std::cos(k * kPi / 2), std::sin(k * kPi / 2)), 5.0});
    const Points2 polygon = polygon_of(planes);
    ASSERT_GE(polygon.rows(), 3);
    const double radius = radius_of(random);
    const Eigen::Matrix2d expected = reference_moment(planes, radius);
    EXPECT_LT(relative_difference(polygon_disc_second_moment(polygon, radius), expected), 1e-9);
    const double inner = polygon.rowwise().norm().minCoeff(), outer = polygon.rowwise().norm().maxCoeff();
    cases_with_both += inner < radius && radius < outer;
  }
  EXPECT_GT(cases_with_both, 10);  // the mixed triangle/sector case is exercised
}

TEST(PlanarPolygonDisc, WholePolygonInsideIsItsOwnMoment) {
  // The unit square centred at 0 inside B(0,1): ∫x² = 1/12, ∫xy = 0.
  Points2 square(4, 2);
  square << -0.5, -0.5, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5;
  const Eigen::Matrix2d moment = polygon_disc_second_moment(square, 1.0);
  EXPECT_NEAR(moment(0, 0), 1.0 / 12.0, 1e-15);
  EXPECT_NEAR(moment(1, 1), 1.0 / 12.0, 1e-15);
  EXPECT_NEAR(moment(0, 1), 0.0, 1e-15);
}

// Every point's cell as the intersection of all bisectors (no Delaunay), integrated by quadrature.
TEST(PlanarVcm, MatchesAllBisectorReferenceOnRandomClouds) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (const double radius : {0.1, 0.4, 3.0}) {
    SCOPED_TRACE(radius);
    Points2 points(60, 2);
    for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << coordinate(random), coordinate(random);
    const CovarianceList2 vcm = planar_vcm(points, radius);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      std::vector<HalfPlane> planes;
      for (Eigen::Index j = 0; j < points.rows(); ++j) {
        if (j == i) continue;
        const Eigen::Vector2d q = (points.row(j) - points.row(i)).transpose();
        planes.push_back({q.normalized(), 0.5 * q.norm()});
      }
      worst = std::max(worst, relative_difference(vcm[static_cast<std::size_t>(i)], reference_moment(planes, radius)));
    }
    EXPECT_LT(worst, 1e-9);
  }
}

TEST(PlanarVcm, CollinearPointsGiveStrips) {
  // Equally spaced points on a line, spacing s < 2R: an interior cell is the strip |x| ≤ s/2.
  // Vxx = ∫ x²·2√(R² − x²) dx and Vyy = ∫ 2(R² − x²)^{3/2}/3 dx over |x| ≤ s/2 (Simpson, 2000 panels).
  const double spacing = 0.1, radius = 0.5;
  Points2 points(21, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << 0.3 + spacing * i, -0.2;
  const CovarianceList2 vcm = planar_vcm(points, radius);
  double xx = 0.0, yy = 0.0;
  const int panels = 2000;
  for (int k = 0; k <= panels; ++k) {
    const double x = -spacing / 2 + spacing * k / panels;
    const double weight = (k == 0 || k == panels ? 1.0 : (k % 2 ? 4.0 : 2.0)) * spacing / panels / 3.0;
    xx += weight * x * x * 2.0 * std::sqrt(radius * radius - x * x);
    yy += weight * 2.0 * std::pow(radius * radius - x * x, 1.5) / 3.0;
  }
  const Eigen::Matrix2d& middle = vcm[10];
  EXPECT_NEAR(middle(0, 0), xx, 1e-12);
  EXPECT_NEAR(middle(1, 1), yy, 1e-12);
  EXPECT_NEAR(middle(0, 1), 0.0, 1e-15);
}

TEST(PlanarVcm, CopiesShareTheirSite) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  Points2 points(30, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << coordinate(random), coordinate(random);
  Points2 doubled(31, 2);
  doubled << points, points.row(5);
  const CovarianceList2 single = planar_vcm(points, 0.3), copies = planar_vcm(doubled, 0.3);
  EXPECT_LT(relative_difference(copies[5], single[5] / 2.0), 1e-14);
  EXPECT_LT(relative_difference(copies[30], single[5] / 2.0), 1e-14);
  EXPECT_LT(relative_difference(copies[6], single[6]), 1e-14);
}

TEST(PlanarVcm, SameForAnyThreadCountAndTranslation) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  Points2 points(2000, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << coordinate(random), coordinate(random);
  const CovarianceList2 one = planar_vcm(points, 0.2, {.threads = 1});
  const CovarianceList2 four = planar_vcm(points, 0.2, {.threads = 4});
  Points2 moved = points;
  moved.rowwise() += Eigen::RowVector2d(1e6, -2e6);
  const CovarianceList2 far = planar_vcm(moved, 0.2);
  double worst = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i], four[i]);
    worst = std::max(worst, relative_difference(far[i], one[i]));
  }
  EXPECT_LT(worst, 1e-6);  // the input itself is rounded to ~1e-10 at 1e6
}

TEST(PlanarVcm, RejectsBadInput) {
  Points2 points(2, 2);
  points << 0, 0, 1, 1;
  EXPECT_THROW((void)planar_vcm(points, 0.0), std::invalid_argument);
  EXPECT_THROW((void)planar_vcm(Points2(0, 2), 1.0), std::invalid_argument);
  points(1, 0) = std::nan("");
  EXPECT_THROW((void)planar_vcm(points, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
