// tests/estimate/crease_normals_test.cpp — near a crease, the normal of the point's own face.
#include "vcm/estimate/crease_normals.h"

#include "support/analytic_surfaces.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vcm {
namespace {

constexpr double kPi = std::numbers::pi;

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180.0 / kPi;
}

// A right-angled fold (external angle 90°): the VCM's e1 within r of the crease leans to the
// bisector; refitted, a point between a spacing and 3r/4 from the crease has its face's normal.
TEST(CreaseNormals, FoldedRectangleTakesTheOwnFace) {
  const double alpha = 0.5 * kPi, r = 0.1;
  const testing::FoldedRectangle fold = testing::folded_rectangle(40000, alpha, 1.0, 2.0, 3);
  const Points& points = fold.positions;
  const Analysis analysis = analyze(points, convolve(points, compute_vcm(points, r), r));
  Eigen::VectorXi edge = Eigen::VectorXi::Zero(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) edge[i] = fold.crease_distance[i] < r ? 1 : 0;
  const Points refitted = crease_normals(points, analysis.normals, edge, r);
  double before = 0.0, after = 0.0;
  int band = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (fold.border_distance[i] < r) continue;
    const Eigen::Vector3d face(points(i, 0) >= 0.0 ? std::sin(alpha / 2) : -std::sin(alpha / 2), 0.0, std::cos(alpha / 2));
    if (edge[i] == 0) {
      ASSERT_EQ(refitted.row(i), analysis.normals.row(i));  // only the edge rows change
      continue;
    }
    if (fold.crease_distance[i] < 0.2 * r || fold.crease_distance[i] > 0.75 * r) continue;
    ++band;
    before += degrees_between(analysis.normals.row(i).transpose(), face);
    after += degrees_between(refitted.row(i).transpose(), face);
    ASSERT_GT(refitted.row(i).dot(analysis.normals.row(i)), 0.0);  // the side of the given normal
  }
  ASSERT_GT(band, 1000);
  std::printf("[crease normals] 90-degree fold, 0.2r-0.75r from the crease: e1 %.2f deg, refitted %.2f deg\n",
              before / band, after / band);
  EXPECT_LT(after / band, 1.0);
  EXPECT_GT(before / band, 5.0);
}

TEST(CreaseNormals, RejectsBadArguments) {
  const Points points = Points::Random(50, 3);
  const Points normals = Points::Constant(50, 3, 1.0 / std::sqrt(3.0));
  const Eigen::VectorXi edge = Eigen::VectorXi::Ones(50);
  EXPECT_THROW((void)crease_normals(points, normals, edge, 0.0), std::invalid_argument);
  EXPECT_THROW((void)crease_normals(points, normals, Eigen::VectorXi::Ones(3), 0.1), std::invalid_argument);
  EXPECT_THROW((void)crease_normals(points, normals, edge, 0.1, {.max_fit_points = 2}), std::invalid_argument);
}

}  // namespace
}  // namespace vcm
