// tests/voronoi/delaunay_neighbors_test.cpp — delaunay_neighbors against brute-force Delaunay
// (empty circumspheres over all quadruples), brute-force hulls and hand-checkable degenerate clouds.
#include "vcm/voronoi/delaunay_neighbors.h"

#include "support/shapes.h"
#include "vcm/covariance/cell_second_moment.h"
#include "voronoi/clip_by_neighbors.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <mutex>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vcm {
namespace {

using Edge = std::pair<Eigen::Index, Eigen::Index>;  // (smaller row, larger row)
using EdgeSet = std::set<Edge>;

std::vector<Eigen::Index> neighbors_of(const DelaunayNeighbors& result, Eigen::Index i) {
  const auto row = static_cast<std::size_t>(i);
  return {result.indices.begin() + static_cast<std::ptrdiff_t>(result.offsets[row]),
          result.indices.begin() + static_cast<std::ptrdiff_t>(result.offsets[row + 1])};
}

Edge make_edge(Eigen::Index a, Eigen::Index b) { return {std::min(a, b), std::max(a, b)}; }

// Shape and sanity checks that every result must pass, and the edge set over representative rows.
EdgeSet checked_edges(const Points& points, const DelaunayNeighbors& result) {
  const auto count = static_cast<std::size_t>(points.rows());
  EXPECT_EQ(result.site_of.size(), count);
  EXPECT_EQ(result.copy_count.size(), count);
  EXPECT_EQ(result.offsets.size(), count + 1);
  EXPECT_EQ(result.offsets.front(), 0u);
  EXPECT_EQ(result.offsets.back(), result.indices.size());
  EdgeSet edges;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    SCOPED_TRACE(i);
    const std::vector<Eigen::Index> list = neighbors_of(result, i);
    EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
    EXPECT_EQ(std::adjacent_find(list.begin(), list.end()), list.end()) << "repeated neighbour";
    for (const Eigen::Index q : list) {
      if (q < 0 || q >= points.rows()) {
        ADD_FAILURE() << "row " << q << " out of range";
        continue;
      }
      EXPECT_EQ(result.site_of[static_cast<std::size_t>(q)], q) << "neighbour is not a representative";
      EXPECT_NE(q, result.site_of[static_cast<std::size_t>(i)]) << "own site listed";
      if (result.site_of[static_cast<std::size_t>(i)] == i) edges.insert(make_edge(i, q));
    }
  }
  // Symmetry: q lists p whenever p lists q.
  for (const auto& [a, b] : edges) {
    const std::vector<Eigen::Index> list_a = neighbors_of(result, a), list_b = neighbors_of(result, b);
    EXPECT_TRUE(std::binary_search(list_a.begin(), list_a.end(), b));
    EXPECT_TRUE(std::binary_search(list_b.begin(), list_b.end(), a));
  }
  return edges;
}

// Brute force, general position: (p, q) is a Delaunay edge iff it is an edge of a tetrahedron
// whose circumsphere has no sample strictly inside (every Delaunay edge lies in a tetrahedron once
// the cloud spans 3D). All quadruples, O(n⁵): fine for a few dozen points.
EdgeSet brute_force_delaunay_3(const Points& points) {
  EdgeSet edges;
  const Eigen::Index n = points.rows();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b)
      for (Eigen::Index c = b + 1; c < n; ++c)
        for (Eigen::Index d = c + 1; d < n; ++d) {
          const Eigen::Vector3d pa = points.row(a).transpose();
          Eigen::Matrix3d m;
          m.row(0) = points.row(b) - points.row(a);
          m.row(1) = points.row(c) - points.row(a);
          m.row(2) = points.row(d) - points.row(a);
          const double det = m.determinant();
          if (std::abs(det) < 1e-14) continue;  // flat: not a tetrahedron
          const Eigen::Vector3d rhs = 0.5 * m.rowwise().squaredNorm();
          const Eigen::Vector3d center = pa + m.partialPivLu().solve(rhs);
          const double squared_radius = (center - pa).squaredNorm();
          bool empty = true;
          for (Eigen::Index e = 0; e < n && empty; ++e)
            if (e != a && e != b && e != c && e != d)
              empty = (points.row(e).transpose() - center).squaredNorm() >= squared_radius * (1 - 1e-12);
          if (!empty) continue;
          const Eigen::Index v[4] = {a, b, c, d};
          for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) edges.insert(make_edge(v[i], v[j]));
        }
  return edges;
}

// Brute force in the plane z = const, general position: triangles with an empty circumcircle.
EdgeSet brute_force_delaunay_2(const Points& points) {
  EdgeSet edges;
  const Eigen::Index n = points.rows();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b)
      for (Eigen::Index c = b + 1; c < n; ++c) {
        Eigen::Matrix2d m;
        m << points(b, 0) - points(a, 0), points(b, 1) - points(a, 1), points(c, 0) - points(a, 0),
            points(c, 1) - points(a, 1);
        if (std::abs(m.determinant()) < 1e-14) continue;
        const Eigen::Vector2d rhs = 0.5 * m.rowwise().squaredNorm();
        const Eigen::Vector2d center = Eigen::Vector2d(points(a, 0), points(a, 1)) + m.partialPivLu().solve(rhs);
        const double squared_radius = (center - Eigen::Vector2d(points(a, 0), points(a, 1))).squaredNorm();
        bool empty = true;
        for (Eigen::Index e = 0; e < n && empty; ++e)
          if (e != a && e != b && e != c)
            empty = (Eigen::Vector2d(points(e, 0), points(e, 1)) - center).squaredNorm() >= squared_radius * (1 - 1e-12);
        if (!empty) continue;
        edges.insert(make_edge(a, b));
        edges.insert(make_edge(a, c));
        edges.insert(make_edge(b, c));
      }
  return edges;
}

// Brute force: edges of the convex hull's triangles (no four points coplanar).
EdgeSet brute_force_hull_edges(const Points& points) {
  EdgeSet edges;
  const Eigen::Index n = points.rows();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b)
      for (Eigen::Index c = b + 1; c < n; ++c) {
        const Eigen::Vector3d pa = points.row(a).transpose();
        const Eigen::Vector3d normal = (points.row(b).transpose() - pa).cross(points.row(c).transpose() - pa);
        int above = 0, below = 0;
        for (Eigen::Index e = 0; e < n; ++e) {
          if (e == a || e == b || e == c) continue;
          const double side = normal.dot(points.row(e).transpose() - pa);
          above += side > 0;
          below += side < 0;
        }
        if (above > 0 && below > 0) continue;
        edges.insert(make_edge(a, b));
        edges.insert(make_edge(a, c));
        edges.insert(make_edge(b, c));
      }
  return edges;
}

std::size_t max_list_size(const DelaunayNeighbors& result) {
  std::size_t largest = 0;
  for (std::size_t i = 0; i + 1 < result.offsets.size(); ++i)
    largest = std::max(largest, result.offsets[i + 1] - result.offsets[i]);
  return largest;
}

// In general position the Delaunay edges are exactly the pairs whose bisector facet has positive
// area (the true Voronoi neighbours), so the sets must be equal.
TEST(DelaunayNeighbors, RandomCloudsMatchBruteForceDelaunay) {
  for (const unsigned seed : {1u, 2u, 3u})
    for (const int count : {5, 12, 40}) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << count << " points");
      const Points points = testing::cube_volume_points(count, 1.0, seed);
      const DelaunayNeighbors result = delaunay_neighbors(points);
      EXPECT_EQ(checked_edges(points, result), brute_force_delaunay_3(points));
      EXPECT_LT(max_list_size(result), 40u);
      for (const int copies : result.copy_count) EXPECT_EQ(copies, 1);
      for (Eigen::Index i = 0; i < points.rows(); ++i) EXPECT_EQ(result.site_of[static_cast<std::size_t>(i)], i);
    }
}

// Coordinates are kept as given: a cloud near (1e6, 1e6, 1e6) must give the same triangulation as
// the same cloud shifted to the origin (p − 1e6 is exact here, by Sterbenz's lemma).
TEST(DelaunayNeighbors, FarFromOriginMatchesShiftedBruteForce) {
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Points far(30, 3), shifted(30, 3);
  for (Eigen::Index i = 0; i < far.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      far(i, k) = 1e6 + uniform(generator);
      shifted(i, k) = far(i, k) - 1e6;
    }
  EXPECT_EQ(checked_edges(far, delaunay_neighbors(far)), brute_force_delaunay_3(shifted));
}

// Five points given twice: each pair shares the smaller row as its site, both rows get the list
// of the cloud without the copies, and no list names the point itself or its copy.
TEST(DelaunayNeighbors, DuplicatesShareTheRepresentativeList) {
  const Points base = testing::cube_volume_points(30, 1.0, 11);
  const std::vector<Eigen::Index> copied = {3, 7, 11, 19, 25};
  Points points(base.rows() + static_cast<Eigen::Index>(copied.size()), 3);
  points.topRows(base.rows()) = base;
  for (std::size_t k = 0; k < copied.size(); ++k) points.row(base.rows() + static_cast<Eigen::Index>(k)) = base.row(copied[k]);
  const DelaunayNeighbors with_copies = delaunay_neighbors(points);
  const DelaunayNeighbors without = delaunay_neighbors(base);
  checked_edges(points, with_copies);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    SCOPED_TRACE(i);
    const Eigen::Index original = i < base.rows() ? i : copied[static_cast<std::size_t>(i - base.rows())];
    const bool is_copied = std::find(copied.begin(), copied.end(), original) != copied.end();
    EXPECT_EQ(with_copies.copy_count[static_cast<std::size_t>(i)], is_copied ? 2 : 1);
    EXPECT_EQ(with_copies.site_of[static_cast<std::size_t>(i)], original);
    const std::vector<Eigen::Index> list = neighbors_of(with_copies, i);
    EXPECT_EQ(list, neighbors_of(without, original));
    EXPECT_EQ(std::count(list.begin(), list.end(), i), 0);
    EXPECT_EQ(std::count(list.begin(), list.end(), original), 0);
    for (const Eigen::Index q : list) EXPECT_LT(q, base.rows()) << "a copy row is listed";
  }
}

// 0.0 and −0.0 are the same coordinate, so the two rows are one site.
TEST(DelaunayNeighbors, SignedZerosAreOneSite) {
  Points points(5, 3);
  points << 0.0, 0.0, 0.0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -0.0, 0.0, -0.0;
  const DelaunayNeighbors result = delaunay_neighbors(points);
  checked_edges(points, result);
  EXPECT_EQ(result.site_of[4], 0);
  EXPECT_EQ(result.copy_count[0], 2);
  EXPECT_EQ(result.copy_count[4], 2);
  EXPECT_EQ(neighbors_of(result, 4), (std::vector<Eigen::Index>{1, 2, 3}));
}

// Random points in a plane (dimension 2): the 2D Delaunay neighbours, exactly.
TEST(DelaunayNeighbors, CoplanarCloudGivesPlanarDelaunay) {
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Points points(30, 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << uniform(generator), uniform(generator), 2.5;
  // The sites are perturbed into a thin 3D cloud (delaunay_neighbors.h): every 2D Delaunay edge is
  // listed, and the extra edges (through flat tetrahedra) cannot cut a cell.
  const EdgeSet edges = checked_edges(points, delaunay_neighbors(points));
  for (const Edge& edge : brute_force_delaunay_2(points)) EXPECT_TRUE(edges.count(edge)) << edge.first << "-" << edge.second;
}

// A square grid (coplanar, four co-circular points per square): the four axis neighbours
// (positive-area facets) are listed; the perturbed sites add diagonals and other edges of the
// perturbed hull, whose bisectors only touch or miss the prism cell.
TEST(DelaunayNeighbors, PlanarGridListsEveryAxisNeighbour) {
  const int side = 7;
  const double spacing = 0.5;
  const Points points = testing::planar_grid(side, spacing);
  const DelaunayNeighbors result = delaunay_neighbors(points);
  const EdgeSet edges = checked_edges(points, result);
  std::size_t axis_edges = 0;
  for (const auto& [a, b] : edges) axis_edges += (points.row(a) - points.row(b)).norm() < spacing * (1 + 1e-12);
  EXPECT_EQ(axis_edges, static_cast<std::size_t>(2 * side * (side - 1)));
}

// Two sites 1e-20 apart near the origin in a box reaching 2e6: centring the sites for the
// perturbed triangulation rounds them onto one point, so the exact coordinates are triangulated.
TEST(DelaunayNeighbors, SitesThatCentringWouldMergeAreKept) {
  Points points(6, 3);
  points << 1e-20, 0, 0, 2e-20, 0, 0, 2e6, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  const DelaunayNeighbors result = delaunay_neighbors(points);
  checked_edges(points, result);
  const std::vector<Eigen::Index> first = neighbors_of(result, 0);
  EXPECT_TRUE(std::find(first.begin(), first.end(), 1) != first.end()) << "the two close sites are neighbours";
}

// Exactly collinear points, in shuffled order: predecessor and successor are listed (the
// perturbed sites are a thin 3D cloud, so other points may be listed as well).
TEST(DelaunayNeighbors, CollinearPointsListTheirTwoNeighboursOnTheLine) {
  const int count = 20;
  std::vector<int> steps(count);
  std::iota(steps.begin(), steps.end(), -5);
  std::mt19937 generator(3);
  std::shuffle(steps.begin(), steps.end(), generator);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) points.row(i) << 0.25 * steps[i], 0.5 * steps[i], 0.75 * steps[i];
  const DelaunayNeighbors result = delaunay_neighbors(points);
  checked_edges(points, result);
  for (int i = 0; i < count; ++i) {
    SCOPED_TRACE(i);
    const std::vector<Eigen::Index> listed = neighbors_of(result, i);
    for (int j = 0; j < count; ++j)
      if (std::abs(steps[j] - steps[i]) == 1) EXPECT_TRUE(std::find(listed.begin(), listed.end(), j) != listed.end()) << j;
  }
}

// Points on a sphere: the true Voronoi neighbours are the hull edges (all cells meet near the
// centre, interior edges have facets of nearly zero area); they must all be listed.
TEST(DelaunayNeighbors, SpherePointsListEveryHullEdge) {
  for (const unsigned seed : {4u, 9u}) {
    SCOPED_TRACE(seed);
    const Points points = testing::sphere_points(60, 1.0, seed);
    const DelaunayNeighbors result = delaunay_neighbors(points);
    const EdgeSet edges = checked_edges(points, result);
    const EdgeSet hull = brute_force_hull_edges(points);
    EXPECT_EQ(hull.size(), static_cast<std::size_t>(3 * points.rows() - 6));
    for (const Edge& edge : hull) EXPECT_TRUE(edges.count(edge)) << edge.first << "-" << edge.second;
    EXPECT_LT(max_list_size(result), static_cast<std::size_t>(points.rows()));
  }
}

// Thirty integer points with |p|² = 25, exactly co-spherical (many co-planar hull faces):
// must not hang or crash, and the symbolic perturbation makes the answer thread independent.
TEST(DelaunayNeighbors, ExactlyCosphericalPointsAreHandled) {
  std::vector<Eigen::RowVector3d> rows;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {-1.0, 1.0}) {
      Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
      p[axis] = 5 * sign;
      rows.push_back(p);
      for (const double sign2 : {-1.0, 1.0}) {
        Eigen::RowVector3d q = Eigen::RowVector3d::Zero();
        q[axis] = 3 * sign;
        q[(axis + 1) % 3] = 4 * sign2;
        rows.push_back(q);
        q[(axis + 1) % 3] = 0;
        q[(axis + 2) % 3] = 4 * sign2;
        rows.push_back(q);
      }
    }
  Points points(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = rows[i];
  ASSERT_EQ(points.rows(), 30);
  const DelaunayNeighbors one = delaunay_neighbors(points, {.threads = 1});
  const DelaunayNeighbors two = delaunay_neighbors(points, {.threads = 2});
  const EdgeSet edges = checked_edges(points, one);
  EXPECT_GE(edges.size(), static_cast<std::size_t>(3 * points.rows() - 6));
  for (Eigen::Index i = 0; i < points.rows(); ++i) EXPECT_FALSE(neighbors_of(one, i).empty());
  EXPECT_EQ(one.offsets, two.offsets);
  EXPECT_EQ(one.indices, two.indices);
}

// The triangulation is unique (symbolic perturbation), so lists agree for any thread count,
// element for element (lists are sorted). Enough points for the parallel insertion to run.
// (No degree bound on the sphere: its interior edges, all through the near-common circumcentre,
// reach degrees near 100.)
TEST(DelaunayNeighbors, ThreadCountsAgree) {
  for (const bool on_sphere : {false, true}) {
    SCOPED_TRACE(on_sphere ? "sphere" : "cube");
    const Points points = on_sphere ? testing::sphere_points(10000, 1.0, 21) : testing::cube_volume_points(10000, 1.0, 21);
    const DelaunayNeighbors one = delaunay_neighbors(points, {.threads = 1});
    const DelaunayNeighbors two = delaunay_neighbors(points, {.threads = 2});
    const DelaunayNeighbors all = delaunay_neighbors(points);
    checked_edges(points, one);
    EXPECT_EQ(one.offsets, two.offsets);
    EXPECT_EQ(one.indices, two.indices);
    EXPECT_EQ(one.indices, all.indices);
    // With the frame (whose corners are co-spherical and coplanar in fours) too.
    const DelaunayNeighbors framed_one = delaunay_neighbors(points, {.threads = 1, .offset_radius = 0.1});
    const DelaunayNeighbors framed_two = delaunay_neighbors(points, {.threads = 2, .offset_radius = 0.1});
    EXPECT_EQ(framed_one.offsets, framed_two.offsets);
    EXPECT_EQ(framed_one.indices, framed_two.indices);
    if (!on_sphere) {
      EXPECT_LT(max_list_size(one), 60u);
    }
  }
}

// The frame (options.offset_radius = R) may drop Delaunay edges, but only those whose bisector
// cannot bound the cell within the cube [−R, R]³: the lists are subsets of the frameless ones and
// clip the cube to the same cell, whose moments (eq. 2.1) then agree to rounding. On a cube's
// surface every sample is on the hull and the frame drops the hull's long edges. "Rounding": the
// two lists clip in different orders, so the two polytopes' vertices differ in their last bits,
// and at R = 20 their moments evaluated in long double already differ by up to 1.3e-12 relative
// on the cube's surface (the double results by 2.7e-12); a bisector wrongly dropped would change
// a moment by far more than the 1e-11 allowed.
TEST(DelaunayNeighbors, FrameKeepsEveryCellWithinTheCube) {
  struct Cloud {
    const char* name;
    Points points;
  };
  const Cloud clouds[] = {{"cube surface", testing::cube_surface_points(3000, 1.0, 5)},
                          {"sphere", testing::sphere_points(3000, 1.0, 6)},
                          {"cube volume", testing::cube_volume_points(2000, 1.0, 7)}};
  for (const Cloud& cloud : clouds) {
    const Points& points = cloud.points;
    const DelaunayNeighbors plain = delaunay_neighbors(points);
    for (const double offset_radius : {0.02, 0.2, 20.0}) {
      SCOPED_TRACE(::testing::Message() << cloud.name << ", R = " << offset_radius);
      const DelaunayNeighbors framed = delaunay_neighbors(points, {.offset_radius = offset_radius});
      checked_edges(points, framed);
      ASSERT_EQ(framed.site_of, plain.site_of);
      if (std::string(cloud.name) == "cube surface") EXPECT_LT(framed.indices.size(), plain.indices.size());
      ConvexCell with_frame, without_frame;
      double largest_difference = 0.0;
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const std::vector<Eigen::Index> kept = neighbors_of(framed, i), all = neighbors_of(plain, i);
        ASSERT_TRUE(std::includes(all.begin(), all.end(), kept.begin(), kept.end())) << "row " << i;
        detail::clip_by_neighbors(points, i, kept.data(), kept.data() + kept.size(), offset_radius, with_frame);
        detail::clip_by_neighbors(points, i, all.data(), all.data() + all.size(), offset_radius, without_frame);
        const Covariance expected = cell_second_moment(without_frame, offset_radius);
        largest_difference = std::max(
            largest_difference, (cell_second_moment(with_frame, offset_radius) - expected).norm() / expected.norm());
      }
      EXPECT_LT(largest_difference, 1e-11);
    }
  }
}

TEST(DelaunayNeighbors, TinyCloudsAreHandled) {
  const DelaunayNeighbors empty = delaunay_neighbors(Points(0, 3));
  EXPECT_TRUE(empty.site_of.empty());
  EXPECT_EQ(empty.offsets, std::vector<std::size_t>{0});

  Points single(1, 3);
  single << 1, 2, 3;
  EXPECT_EQ(delaunay_neighbors(single).offsets, (std::vector<std::size_t>{0, 0}));

  Points same(4, 3);
  same.rowwise() = Eigen::RowVector3d(1, 2, 3);
  const DelaunayNeighbors copies = delaunay_neighbors(same);
  EXPECT_EQ(copies.indices.size(), 0u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(copies.site_of[i], 0);
    EXPECT_EQ(copies.copy_count[i], 4);
  }

  Points pair(3, 3);
  pair << 0, 0, 0, 1, 1, 1, 0, 0, 0;
  const DelaunayNeighbors two = delaunay_neighbors(pair, {.threads = 2});
  EXPECT_EQ(neighbors_of(two, 0), std::vector<Eigen::Index>{1});
  EXPECT_EQ(neighbors_of(two, 1), std::vector<Eigen::Index>{0});
  EXPECT_EQ(neighbors_of(two, 2), std::vector<Eigen::Index>{1});

  Points triangle(3, 3);
  triangle << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  EXPECT_EQ(checked_edges(triangle, delaunay_neighbors(triangle)).size(), 3u);
  Points tetrahedron(4, 3);
  tetrahedron << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_EQ(checked_edges(tetrahedron, delaunay_neighbors(tetrahedron, {.threads = 2})).size(), 6u);
}

// for_each_delaunay_star hands each distinct site, once, the list that delaunay_neighbors stores
// for its row, with its copy count; copies are not visited. Clouds of every dimension CGAL
// reaches (0 to 3), with duplicates, with and without the frame, on one and two threads.
TEST(DelaunayNeighbors, EachStarIsTheStoredList) {
  std::vector<Points> clouds;
  Points with_copies(34, 3);
  with_copies.topRows(30) = testing::cube_volume_points(30, 1.0, 11);
  for (int k = 0; k < 4; ++k) with_copies.row(30 + k) = with_copies.row(3 * k + 1);
  clouds.push_back(with_copies);
  clouds.push_back(testing::sphere_points(60, 1.0, 4));
  clouds.push_back(testing::planar_grid(6, 0.5));
  Points single(2, 3), pair(3, 3), triangle(3, 3);
  single << 1, 2, 3, 1, 2, 3;
  pair << 0, 0, 0, 1, 1, 1, 0, 0, 0;
  triangle << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  clouds.insert(clouds.end(), {single, pair, triangle});
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    for (const DelaunayOptions options : {DelaunayOptions{.threads = 1}, DelaunayOptions{.threads = 2, .offset_radius = 0.3}}) {
      SCOPED_TRACE("cloud " + std::to_string(c) + ", threads " + std::to_string(options.threads));
      const Points& points = clouds[c];
      const DelaunayNeighbors stored = delaunay_neighbors(points, options);
      std::mutex mutex;
      std::vector<int> visits(static_cast<std::size_t>(points.rows()), 0);
      std::vector<std::vector<Eigen::Index>> lists(visits.size());
      std::vector<int> copy_counts(visits.size(), 0);
      const DelaunaySites sites = for_each_delaunay_star(points, options, [&](Eigen::Index site, int copy_count, std::span<const Eigen::Index> list) {
        const std::lock_guard lock(mutex);
        const auto row = static_cast<std::size_t>(site);
        ++visits[row];
        lists[row].assign(list.begin(), list.end());
        copy_counts[row] = copy_count;
      });
      EXPECT_EQ(sites.site_of, stored.site_of);
      EXPECT_EQ(sites.copy_count, stored.copy_count);
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const auto row = static_cast<std::size_t>(i);
        if (stored.site_of[row] != i) {
          EXPECT_EQ(visits[row], 0) << "copy " << i << " visited";
          continue;
        }
        EXPECT_EQ(visits[row], 1) << i;
        EXPECT_EQ(lists[row], neighbors_of(stored, i)) << i;
        EXPECT_EQ(copy_counts[row], stored.copy_count[row]) << i;
      }
    }
  }
}

TEST(DelaunayNeighbors, RejectsBadInput) {
  Points points = testing::cube_volume_points(8, 1.0, 1);
  EXPECT_THROW((void)delaunay_neighbors(points, {.threads = -1}), std::invalid_argument);
  EXPECT_THROW((void)delaunay_neighbors(points, {.offset_radius = -1.0}), std::invalid_argument);
  EXPECT_THROW((void)delaunay_neighbors(points, {.offset_radius = INFINITY}), std::invalid_argument);
  points(3, 1) = std::nan("");
  EXPECT_THROW((void)delaunay_neighbors(points), std::invalid_argument);
  points(3, 1) = INFINITY;
  EXPECT_THROW((void)delaunay_neighbors(points), std::invalid_argument);
}

// for_each_voronoi_cell hands each distinct site, once, a cell whose part in B(p, R) is the cube
// clipped by its list's bisectors: the same second moment within 1e-12, whether the cell was read
// from the star or (a frame corner, a flat tetrahedron: the sphere's points near its hull, a
// planar grid) clipped; and the same bits on one and two threads.
TEST(DelaunayNeighbors, EachVoronoiCellIsTheClippedCube) {
  std::vector<std::pair<Points, double>> clouds;
  Points noisy = testing::sphere_points(3000, 1.0, 8);
  std::mt19937 random(3);
  std::normal_distribution<double> gaussian(0.0, 0.01);
  for (Eigen::Index i = 0; i < noisy.rows(); ++i)
    for (int axis = 0; axis < 3; ++axis) noisy(i, axis) += gaussian(random);
  noisy.row(10) = noisy.row(11);  // a copy: one site, visited once
  clouds.emplace_back(noisy, 0.1);
  clouds.emplace_back(testing::planar_grid(12, 0.1), 0.25);
  for (const auto& [points, offset_radius] : clouds) {
    const DelaunayNeighbors lists = delaunay_neighbors(points, {.offset_radius = offset_radius});
    std::vector<std::vector<Covariance>> moments(2, std::vector<Covariance>(static_cast<std::size_t>(points.rows()), Covariance::Zero()));
    for (const int threads : {1, 2}) {
      std::mutex mutex;
      std::vector<int> visits(static_cast<std::size_t>(points.rows()), 0);
      const DelaunaySites sites = for_each_voronoi_cell(
          points, {.threads = threads, .offset_radius = offset_radius}, [&](Eigen::Index site, int, const ConvexCell& cell) {
            const Covariance moment = cell_second_moment(cell, offset_radius);
            const std::lock_guard lock(mutex);
            ++visits[static_cast<std::size_t>(site)];
            moments[static_cast<std::size_t>(threads - 1)][static_cast<std::size_t>(site)] = moment;
          });
      EXPECT_EQ(sites.site_of, lists.site_of);
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const auto row = static_cast<std::size_t>(i);
        EXPECT_EQ(visits[row], lists.site_of[row] == i ? 1 : 0) << i;
        if (lists.site_of[row] != i) continue;
        ConvexCell clipped;
        detail::clip_by_neighbors(points, i, lists.indices.data() + lists.offsets[row],
                                  lists.indices.data() + lists.offsets[row + 1], offset_radius, clipped);
        const Covariance reference = cell_second_moment(clipped, offset_radius);
        EXPECT_LT((moments[static_cast<std::size_t>(threads - 1)][row] - reference).norm(), 1e-12 * reference.norm()) << i;
      }
    }
    EXPECT_EQ(moments[0], moments[1]);
  }
  EXPECT_THROW((void)for_each_voronoi_cell(noisy, {.offset_radius = 0.0}, [](Eigen::Index, int, const ConvexCell&) {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace vcm
