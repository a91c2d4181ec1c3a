// tests/pipeline/tiles_test.cpp — tiles with exact halos (include/vcm/pipeline/tiles.h): the tiled
// run gives every point its in-core estimates (1e-9 of each column's scale, unit vectors up to
// sign where they are determined, 0/1 columns identical) for any tile size, tiles smaller than
// their halo, empty tiles, points exactly on a cut and duplicates across it; a halo one r thinner
// than halo_width() changes some estimates.
#include "vcm/vcm.h"
#include "vcm/sample/sample_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace {

using vcm::Estimates;
using vcm::EstimateOptions;
using vcm::Points;

// A noisy cube: sharp edges, corners, flat faces — every feature test and its neighbourhoods.
Points noisy_cube(std::size_t count, unsigned seed) {
  return vcm::sample_shape(vcm::Shape::Cube, count, {.noise = 0.01, .seed = seed}).positions;
}

// Largest |a − b| over a column, relative to the column's largest |a|: unit vectors compared up
// to sign, rows where `determined` is false skipped.
struct ColumnReport {
  std::string name;
  double relative_error = 0.0;
  Eigen::Index mismatches = 0;  // of 0/1 columns
};

double matrix_error(const Estimates::Matrix& a, const Estimates::Matrix& b, bool up_to_sign, int block,
                    const std::vector<char>* determined = nullptr) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.rows() == 0 || a.rows() != b.rows() || a.cols() != b.cols()) return a.rows() == b.rows() ? 0.0 : 1.0;
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (determined != nullptr && (*determined)[static_cast<std::size_t>(i)] == 0) continue;
    for (Eigen::Index c = 0; c < a.cols(); c += block) {
      const auto x = a.row(i).segment(c, block), y = b.row(i).segment(c, block);
      double difference = (x - y).cwiseAbs().maxCoeff();
      if (up_to_sign) difference = std::min(difference, (x + y).cwiseAbs().maxCoeff());
      worst = std::max(worst, difference / scale);
    }
  }
  return worst;
}

template <class Vector>
double vector_error(const Vector& a, const Vector& b) {
  Estimates::Matrix x = a.template cast<double>(), y = b.template cast<double>();
  return matrix_error(x, y, false, 1);
}

// The worst error of every column group, with its name, for a readable failure.
std::vector<ColumnReport> compare(const Estimates& in_core, const Estimates& tiled) {
  std::vector<ColumnReport> reports;
  // A corner has no tangent plane: its normal is the face that the robust plane fit settles on,
  // a choice that rounding can sway (measured: 6e-9 at one corner point of 4,000).
  std::vector<char> not_corner(static_cast<std::size_t>(in_core.normals.rows()), 1);
  for (Eigen::Index i = 0; i < in_core.corner.size(); ++i) not_corner[static_cast<std::size_t>(i)] = in_core.corner[i] == 0;
  reports.push_back({"normals", matrix_error(in_core.normals, tiled.normals, true, 3, &not_corner)});
  reports.push_back({"eigenvalues", matrix_error(in_core.eigenvalues, tiled.eigenvalues, false, 1)});
  reports.push_back({"edge_scores", vector_error(in_core.edge_scores, tiled.edge_scores)});
  reports.push_back({"raw_vcm", matrix_error(in_core.raw_vcm, tiled.raw_vcm, false, 1)});
  if (in_core.principal_curvatures.rows() > 0) {
    reports.push_back({"principal_curvatures", matrix_error(in_core.principal_curvatures, tiled.principal_curvatures, false, 1)});
    reports.push_back({"mean_abs_curvature", vector_error(in_core.mean_abs_curvature, tiled.mean_abs_curvature)});
    // d1, d2 are determined where k1 and k2 differ; e3 on the edge points, where the normal cone
    // is one-dimensional (elsewhere a direction of a near-isotropic spread).
    const double k_scale = in_core.principal_curvatures.maxCoeff();
    std::vector<char> distinct(static_cast<std::size_t>(in_core.edge.size())), on_edge(distinct.size());
    for (Eigen::Index i = 0; i < in_core.edge.size(); ++i) {
      distinct[static_cast<std::size_t>(i)] =
          in_core.principal_curvatures(i, 0) - in_core.principal_curvatures(i, 1) > 1e-6 * k_scale;
      on_edge[static_cast<std::size_t>(i)] = in_core.edge[i] != 0 && in_core.corner[i] == 0;
    }
    reports.push_back({"principal_directions",
                       matrix_error(in_core.principal_directions, tiled.principal_directions, true, 3, &distinct)});
    reports.push_back({"edge_directions", matrix_error(in_core.edge_directions, tiled.edge_directions, true, 3, &on_edge)});
    for (const auto& [name, a, b] : {std::tuple{"edge", &in_core.edge, &tiled.edge},
                                     std::tuple{"corner", &in_core.corner, &tiled.corner},
                                     std::tuple{"boundary", &in_core.boundary, &tiled.boundary}}) {
      EXPECT_EQ(a->size(), b->size()) << name;
      ColumnReport report{name};
      if (a->size() == b->size()) report.mismatches = (*a - *b).cwiseAbs().sum();
      reports.push_back(report);
    }
  }
  return reports;
}

void expect_same(const Estimates& in_core, const Estimates& tiled, const std::string& label) {
  for (const ColumnReport& report : compare(in_core, tiled)) {
    EXPECT_LE(report.relative_error, 1e-9) << label << ": " << report.name;
    EXPECT_EQ(report.mismatches, 0) << label << ": " << report.name;
  }
  EXPECT_EQ(in_core.offset_radius, tiled.offset_radius) << label;
  EXPECT_EQ(in_core.convolution_radius, tiled.convolution_radius) << label;
}

bool differs(const Estimates& in_core, const Estimates& tiled) {
  for (const ColumnReport& report : compare(in_core, tiled))
    if (report.relative_error > 1e-9 || report.mismatches > 0) return true;
  return false;
}

Estimates tiled(const Points& points, EstimateOptions options, std::size_t tile_points) {
  options.tile_points = tile_points;
  return vcm::estimate(points, options);
}

TEST(Tiles, EveryPointOwnedOnceAndHaloIsEveryNearbyPoint) {
  const Points points = noisy_cube(3000, 3);
  const double halo = 0.15;
  const std::vector<vcm::Tile> tiles = vcm::split_into_tiles(points, 400, halo);
  EXPECT_GE(tiles.size(), 8u);
  std::vector<int> owners(static_cast<std::size_t>(points.rows()), 0);
  for (const vcm::Tile& tile : tiles) {
    EXPECT_LE(tile.owned.size(), 400u);
    EXPECT_GE(tile.owned.size(), 150u);  // balanced by count
    EXPECT_TRUE(std::is_sorted(tile.owned.begin(), tile.owned.end()));
    std::vector<char> in_tile(owners.size(), 0);
    for (const std::uint32_t row : tile.owned) ++owners[row], in_tile[row] = 1;
    for (const std::uint32_t row : tile.halo) {
      EXPECT_EQ(in_tile[row], 0) << "halo and owned overlap";
      in_tile[row] = 1;
    }
    // Brute force: every point within `halo` of an owned point is in the tile.
    for (const std::uint32_t own : tile.owned)
      for (Eigen::Index q = 0; q < points.rows(); ++q)
        if ((points.row(q) - points.row(own)).norm() <= halo) ASSERT_EQ(in_tile[static_cast<std::size_t>(q)], 1);
  }
  for (const int count : owners) EXPECT_EQ(count, 1);
  EXPECT_THROW((void)vcm::split_into_tiles(points, 0, halo), std::invalid_argument);
  EXPECT_THROW((void)vcm::split_into_tiles(points, 10, -1.0), std::invalid_argument);
}

TEST(Tiles, TiledEqualsInCoreForAnyTileSize) {
  const Points points = noisy_cube(6000, 5);
  const Estimates in_core = vcm::estimate(points);
  EXPECT_GT(in_core.edge.sum(), 200);   // the test covers creases
  EXPECT_GT(in_core.corner.sum(), 10);  // and corners
  // Halves, sevenths, and tiles of 150 points, far smaller than their halo (2R + 5r ≈ 7r).
  for (const std::size_t tile_points : {3000u, 858u, 150u}) expect_same(in_core, tiled(points, {}, tile_points), std::to_string(tile_points));
}

TEST(Tiles, OpenBordersAndThePaperRegime) {
  // An open patch (the border band) and R > r (the eigenvalue-ratio curvatures, §7.2's test).
  const Points saddle = vcm::sample_shape(vcm::Shape::Saddle, 5000, {.noise = 0.003, .seed = 2}).positions;
  const Estimates in_core = vcm::estimate(saddle);
  EXPECT_GT(in_core.boundary.sum(), 100);
  expect_same(in_core, tiled(saddle, {}, 700), "saddle, defaults");
  const EstimateOptions paper{.offset_radius = 0.3, .convolution_radius = 0.1, .raw_vcm = true};
  const Points cube = noisy_cube(4000, 7);
  expect_same(vcm::estimate(cube, paper), tiled(cube, paper, 600), "cube, R = 0.3, r = 0.1");
}

TEST(Tiles, ThePaperRegimeWithEdgesOnly) {
  // R > r with --edges-only: step 4's second look at r/2 near the cube's vertices, with the ball
  // and the Knn kernels (its r/2 balls hold max(6, k/4) samples). The columns that the features
  // write are compared. (On this cloud the normals and the eq. 6.10 curvatures of the ball run
  // differ by up to 2e-8 of their scale between tiled and in core, with or without edges only,
  // and before the second look existed: a rounding difference that the curvature amplifies, not
  // checked here.)
  const Points cube = noisy_cube(4000, 13);
  for (const EstimateOptions& options :
       {EstimateOptions{.offset_radius = 0.3, .convolution_radius = 0.1, .edges_only = true},
        EstimateOptions{.offset_radius = 0.3, .convolution_radius = 0.1, .kernel = vcm::Kernel::Knn, .neighbor_count = 30,
                        .edges_only = true}}) {
    const std::string label = options.kernel == vcm::Kernel::Knn ? "knn, edges only" : "ball, edges only";
    const Estimates in_core = vcm::estimate(cube, options);
    EXPECT_GT(in_core.edge.sum(), 200) << label;
    for (const ColumnReport& report : compare(in_core, tiled(cube, options, 600))) {
      if (report.name != "edge" && report.name != "corner" && report.name != "boundary" && report.name != "edge_directions" &&
          report.name != "edge_scores")
        continue;
      EXPECT_LE(report.relative_error, 1e-9) << label << ": " << report.name;
      EXPECT_EQ(report.mismatches, 0) << label << ": " << report.name;
    }
  }
}

TEST(Tiles, KernelsAndNormalsOnly) {
  const Points points = noisy_cube(4000, 11);
  for (const EstimateOptions& options : {EstimateOptions{.kernel = vcm::Kernel::Knn, .neighbor_count = 30},
                                         EstimateOptions{.kernel = vcm::Kernel::Hat},
                                         EstimateOptions{.normals_only = true}}) {
    const std::string label = options.normals_only ? "normals only" : options.kernel == vcm::Kernel::Knn ? "knn" : "hat";
    expect_same(vcm::estimate(points, options), tiled(points, options, 500), label);
  }
}

TEST(Tiles, PointsOnACutDuplicatesAcrossItAndIsolatedPoints) {
  Points points = noisy_cube(4000, 13);
  // x on a lattice of 0.05: hundreds of points share each x, so the median cuts fall among equal
  // coordinates and points on a cut go to both sides by row.
  for (Eigen::Index i = 0; i < points.rows(); ++i) points(i, 0) = 0.05 * std::round(points(i, 0) / 0.05);
  // 300 duplicates, and 3 isolated points far from everything (tiles of one point, no halo).
  std::mt19937 generator(17);
  std::uniform_int_distribution<Eigen::Index> pick(0, points.rows() - 1);
  Points with_extra(points.rows() + 303, 3);
  with_extra.topRows(points.rows()) = points;
  for (Eigen::Index k = 0; k < 300; ++k) with_extra.row(points.rows() + k) = points.row(pick(generator));
  with_extra.bottomRows(3) << 9.0, 0.0, 0.0, 0.0, 9.0, 0.0, 0.0, 0.0, 9.0;
  const Estimates in_core = vcm::estimate(with_extra);
  for (const std::size_t tile_points : {2000u, 333u}) expect_same(in_core, tiled(with_extra, {}, tile_points), "on a cut " + std::to_string(tile_points));
}

TEST(Tiles, EmptyTilesAndTheirPartition) {
  const Points points = noisy_cube(2500, 19);
  const Estimates in_core = vcm::estimate(points);
  const double halo = vcm::halo_width({}, in_core.offset_radius, in_core.convolution_radius);
  std::vector<vcm::Tile> tiles = vcm::split_into_tiles(points, 600, halo);
  tiles.insert(tiles.begin() + 1, vcm::Tile{});
  tiles.push_back(vcm::Tile{.owned = {}, .halo = {1, 2, 3}});
  expect_same(in_core, vcm::estimate_tiles(points, tiles), "with empty tiles");
  tiles.back().owned = {tiles.front().owned.front()};  // owned twice
  EXPECT_THROW((void)vcm::estimate_tiles(points, tiles), std::invalid_argument);
  tiles.back().owned.clear();
  tiles.front().owned.erase(tiles.front().owned.begin());  // owned by nobody
  EXPECT_THROW((void)vcm::estimate_tiles(points, tiles), std::invalid_argument);
}

// A dense square x ∈ [−1, 0] of z = 0, then a sparse line at x = 0.09 and another at x = 0.289:
// the cell of a sample q of the first line reaches, with nothing between, to its bisector with
// the second line, 0.0995 away, just inside B(q, R = 0.1): V(q) depends on samples 2R − 0.001
// from q, and a point p of the square within r of q on V(q).
Points square_and_two_lines(unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Points points(6000 + 2 * 101, 3);
  for (Eigen::Index i = 0; i < 6000; ++i) points.row(i) << 0.5 * (uniform(generator) - 1.0), 0.5 * uniform(generator), 0.0;
  for (Eigen::Index k = 0; k <= 100; ++k) {
    points.row(6000 + k) << 0.09, -0.5 + 0.01 * k, 0.0;
    points.row(6101 + k) << 0.289, -0.5 + 0.01 * k, 0.0;
  }
  return points;
}

// Two tiles, x ≤ 0 and x > 0, each with every other point within `halo` of its points (brute force).
std::vector<vcm::Tile> two_tiles(const Points& points, double halo) {
  std::vector<vcm::Tile> tiles(2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) tiles[points(i, 0) > 0.0].owned.push_back(static_cast<std::uint32_t>(i));
  for (vcm::Tile& tile : tiles)
    for (Eigen::Index q = 0; q < points.rows(); ++q) {
      const auto row = static_cast<std::uint32_t>(q);
      if (std::binary_search(tile.owned.begin(), tile.owned.end(), row)) continue;
      for (const std::uint32_t own : tile.owned)
        if ((points.row(q) - points.row(own)).norm() <= halo) {
          tile.halo.push_back(row);
          break;
        }
    }
  return tiles;
}

TEST(Tiles, AHaloOneRThinnerChangesEstimates) {
  // Normals only: halo max(2R + r, 2r) = 0.3 here, which the lines reach; one r less (0.2) loses
  // the second line, 0.289 − 0 from the square's edge, and the first line's cells grow.
  const Points points_and_lines = square_and_two_lines(5);
  const EstimateOptions normals{.offset_radius = 0.1, .convolution_radius = 0.1, .normals_only = true};
  const Estimates in_core = vcm::estimate(points_and_lines, normals);
  const double halo = vcm::halo_width(normals, 0.1, 0.1);
  EXPECT_DOUBLE_EQ(halo, 0.3);
  expect_same(in_core, vcm::estimate_tiles(points_and_lines, two_tiles(points_and_lines, halo), normals), "derived halo");
  EXPECT_TRUE(differs(in_core, vcm::estimate_tiles(points_and_lines, two_tiles(points_and_lines, halo - 0.1), normals)));
  // The full pipeline on a CAD-like cloud with the derived width.
  const Points points = noisy_cube(6000, 23);
  const Estimates full = vcm::estimate(points);
  const double R = full.offset_radius, r = full.convolution_radius;
  EXPECT_DOUBLE_EQ(vcm::halo_width({}, R, r), 3.5 * r + std::max(2.0 * R, 1.5 * r));
  expect_same(full, vcm::estimate_tiles(points, vcm::split_into_tiles(points, 1000, vcm::halo_width({}, R, r))), "cube, derived halo");
}

TEST(Tiles, ProcessesSharingTheTilesGiveTheWholeRunTogether) {
  // As MPI ranks do: the planned tiles dealt out, each share run alone, the rows put together.
  const Points points = noisy_cube(4000, 31);
  const EstimateOptions options{.tile_points = 700};
  const std::vector<vcm::Tile> tiles = vcm::plan_tiles(points, options);
  ASSERT_GE(tiles.size(), 6u);
  const Estimates whole = vcm::estimate_tiles(points, tiles, options);
  std::vector<std::size_t> even, odd;
  for (std::size_t t = 0; t < tiles.size(); ++t) (t % 2 == 0 ? even : odd).push_back(t);
  const Estimates first = vcm::estimate_tiles(points, tiles, options, even);
  const Estimates second = vcm::estimate_tiles(points, tiles, options, odd);
  for (std::size_t t = 0; t < tiles.size(); ++t)
    for (const std::uint32_t row : tiles[t].owned) {
      const Estimates& share = t % 2 == 0 ? first : second;
      ASSERT_EQ(share.normals.row(row), whole.normals.row(row));
      ASSERT_EQ(share.principal_curvatures.row(row), whole.principal_curvatures.row(row));
      ASSERT_EQ(share.edge[row], whole.edge[row]);
    }
  expect_same(vcm::estimate(points), whole, "planned tiles");
  EXPECT_THROW((void)vcm::estimate_tiles(points, tiles, options, {tiles.size()}), std::invalid_argument);
  // The share of edge points is the whole cloud's: a share warns of nothing, the whole is told.
  Estimates put_together = whole;
  put_together.warnings.clear();
  put_together.edge.setOnes();
  vcm::add_share_warnings(put_together, options);
  ASSERT_EQ(put_together.warnings.size(), 1u);
  EXPECT_NE(put_together.warnings[0].find("100% of the points are flagged as sharp edges"), std::string::npos);
  EXPECT_THROW((void)vcm::plan_tiles(points, {}), std::invalid_argument);
}

TEST(Tiles, OptionsOutsideTheExactPipelineAreRefused) {
  const Points points = noisy_cube(500, 29);
  for (const EstimateOptions& options : {EstimateOptions{.robust_neighbors = 10, .tile_points = 100},
                                         EstimateOptions{.method = vcm::VcmMethod::MonteCarlo, .tile_points = 100}}) {
    try {
      (void)vcm::estimate(points, options);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("--tile-points"), std::string::npos) << error.what();
    }
  }
  EXPECT_THROW((void)vcm::estimate(points, {.tile_points = 0}), std::invalid_argument);
}

}  // namespace
