// tests/pipeline/estimate_test.cpp — vcm::estimate and vcm::segment (include/vcm/pipeline/): the
// CLI's output bytes from one library call, the derived radii and their reasons, the options'
// checks with the CLI's messages, and the estimates on an analytic shape.
#include "vcm/vcm.h"

#include <gtest/gtest.h>

#include "support/run_cli.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace {

namespace fs = std::filesystem;

vcm::Points unit_sphere(int count, std::uint32_t seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  vcm::Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d p(normal(generator), normal(generator), normal(generator));
    points.row(i) = p.normalized().transpose();
  }
  return points;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::string expect_invalid(const vcm::EstimateOptions& options, const vcm::Points& points) {
  try {
    (void)vcm::estimate(points, options);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(Estimate, WhereTheFitFailsTheCurvatureIsEquationSixTen) {
  // A dense unit sphere and three short rows of 4 samples far from it and from each other: a
  // row's fit has fewer than 6 samples within 2r, so the fit run writes eq. 6.10's k1 k2 there
  // (computed only because some fit failed), and the quadric's elsewhere.
  const Eigen::Index sphere = 2000, rows = 3, per_row = 4;
  vcm::Points points(sphere + rows * per_row, 3);
  std::mt19937 random(5);
  std::normal_distribution<double> gaussian;
  for (Eigen::Index i = 0; i < sphere; ++i) {
    const Eigen::Vector3d p(gaussian(random), gaussian(random), gaussian(random));
    points.row(i) = p.normalized().transpose();
  }
  for (Eigen::Index row = 0; row < rows; ++row)
    for (Eigen::Index k = 0; k < per_row; ++k) {
      Eigen::Vector3d p = 5.0 * Eigen::Vector3d::Unit(row);
      p += 0.1 * static_cast<double>(k) * Eigen::Vector3d::Unit((row + 1) % 3) + 0.03 * static_cast<double>(k * k) * Eigen::Vector3d::Unit((row + 2) % 3);
      points.row(sphere + row * per_row + k) = p.transpose();
    }
  const vcm::EstimateOptions fit{.offset_radius = 0.25, .convolution_radius = 0.25, .curvature = vcm::CurvatureEstimator::Fit};
  vcm::EstimateOptions ratios = fit;
  ratios.curvature = vcm::CurvatureEstimator::EigenvalueRatios;
  const vcm::Estimates with_fit = vcm::estimate(points, fit), with_ratios = vcm::estimate(points, ratios);
  // The rows' eq. 6.10 curvatures are 0 (their tangential eigenvalues vanish once the cells'
  // thickness is removed), as the fit's fallback is; its directions are unit eigenvectors, the
  // fallback's zero vectors, so they tell the two apart.
  for (Eigen::Index i = sphere; i < points.rows(); ++i) {
    EXPECT_EQ(with_fit.principal_curvatures.row(i), with_ratios.principal_curvatures.row(i)) << "row " << i;
    EXPECT_EQ(with_fit.principal_directions.row(i), with_ratios.principal_directions.row(i)) << "row " << i;
    EXPECT_NEAR(with_fit.principal_directions.row(i).head<3>().norm(), 1.0, 1e-12)
        << "eq. 6.10 is not the fit's zero fallback, row " << i;
  }
  double fitted_k1 = 0.0;
  for (Eigen::Index i = 0; i < sphere; ++i) fitted_k1 += with_fit.principal_curvatures(i, 0) / static_cast<double>(sphere);
  EXPECT_NEAR(fitted_k1, 1.0, 0.05);
  EXPECT_NE(with_fit.principal_curvatures.topRows(sphere), with_ratios.principal_curvatures.topRows(sphere));
}

TEST(Estimate, OneLibraryCallWritesTheBytesOfTheCli) {
  const fs::path folder = fs::temp_directory_path() / ("vcm_pipeline_test_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const std::string input = std::string(VCM_SOURCE_DIR) + "/examples/data/fandisk.xyz";
  const fs::path from_cli = folder / "cli.ply", from_library = folder / "library.ply";
  const vcm::testing::RunResult cli = vcm::testing::run_vcm("estimate " + input + " -o " + from_cli.string() + " --kernel hat -r 0.05");
  ASSERT_EQ(cli.exit_code, 0) << cli.output;
  const vcm::PointCloud cloud = vcm::read_point_cloud(input);
  const vcm::Estimates estimates = vcm::estimate(cloud.positions, {.convolution_radius = 0.05, .kernel = vcm::Kernel::Hat});
  vcm::write_point_cloud(from_library.string(), vcm::estimate_columns(estimates), vcm::estimate_table(cloud.positions, estimates));
  EXPECT_EQ(file_bytes(from_cli), file_bytes(from_library));
  fs::remove_all(folder);
}

TEST(Estimate, NormalsRadialAndCurvatureOneOnTheUnitSphereWithDerivedRadii) {
  const vcm::Points points = unit_sphere(5000, 7);
  std::vector<std::string> lines;
  const vcm::Estimates estimates = vcm::estimate(points, {.log = [&](std::string_view line) { lines.emplace_back(line); }});
  EXPECT_EQ(estimates.convolution_radius_origin, "B(p,r) holds ~50 points");
  EXPECT_EQ(estimates.offset_radius_origin, "min(r, radius of ~50 samples)");
  EXPECT_DOUBLE_EQ(estimates.offset_radius, estimates.convolution_radius);
  EXPECT_NEAR(estimates.convolution_radius, std::sqrt(50.0 / 5000.0 * 4.0), 0.03);  // π r² · N/(4π) = 50
  ASSERT_EQ(estimates.normals.rows(), 5000);
  ASSERT_EQ(estimates.principal_curvatures.cols(), 2);
  double worst_angle = 0.0, worst_curvature = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double cosine = std::abs(estimates.normals.row(i).dot(points.row(i)));
    worst_angle = std::max(worst_angle, std::acos(std::min(1.0, cosine)));
    worst_curvature = std::max({worst_curvature, std::abs(estimates.principal_curvatures(i, 0) - 1.0),
                                std::abs(estimates.principal_curvatures(i, 1) - 1.0)});
  }
  EXPECT_LT(worst_angle * 180.0 / M_PI, 1.0);
  EXPECT_LT(worst_curvature, 0.1);
  EXPECT_EQ(estimates.edge.sum() + estimates.corner.sum() + estimates.boundary.sum(), 0);
  EXPECT_TRUE(estimates.warnings.empty());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("convolution radius r = ", 0), 0u) << lines.front();
}

TEST(Estimate, GivenRadiiAreKeptAndNormalsOnlyReturnsNoFeatures) {
  const vcm::Points points = unit_sphere(2000, 3);
  const vcm::Estimates estimates = vcm::estimate(points, {.offset_radius = 0.3, .convolution_radius = 0.2, .normals_only = true});
  EXPECT_EQ(estimates.offset_radius, 0.3);
  EXPECT_EQ(estimates.offset_radius_origin, "given");
  EXPECT_EQ(estimates.normals.rows(), 2000);
  EXPECT_EQ(estimates.principal_curvatures.rows(), 0);
  EXPECT_EQ(estimates.edge.rows(), 0);
  EXPECT_EQ(vcm::estimate_columns(estimates).size(), 10u);
}

TEST(Estimate, BadOptionsAndPointsGiveTheCliMessages) {
  const vcm::Points points = unit_sphere(200, 5);
  EXPECT_EQ(expect_invalid({.offset_radius = -1.0}, points), "--offset-radius: must be a positive number, got -1");
  EXPECT_EQ(expect_invalid({.convolution_radius = 0.0}, points), "--convolution-radius: must be a positive number, got 0");
  EXPECT_EQ(expect_invalid({.robust_neighbors = 1}, points), "--robust: Value 1 not in range 2 to 1000");
  EXPECT_EQ(expect_invalid({.edges_only = true, .normals_only = true}, points), "--normals-only excludes --edges-only");
  EXPECT_EQ(expect_invalid({}, points.topRows(3)), "points: 3 points, at least 4 are needed");
  vcm::Points with_nan = points;
  with_nan(9, 2) = std::nan("");
  EXPECT_EQ(expect_invalid({}, with_nan), "points: row 9: coordinate is not finite (nan)");
  EXPECT_THROW((void)vcm::parse_kernel("box"), std::invalid_argument);
  EXPECT_EQ(vcm::parse_method("monte-carlo"), vcm::VcmMethod::MonteCarlo);
}

TEST(Estimate, AnExceptionFromTheProgressCallbackStopsTheRun) {
  const vcm::Points points = unit_sphere(3000, 9);
  struct Stop {};
  EXPECT_THROW((void)vcm::estimate(points, {.progress = [](std::string_view, std::size_t, std::size_t) { throw Stop{}; }}), Stop);
}

TEST(Segment, ThreeFacesOfACubeCornerAreThreePatches) {
  // Three faces of a cube meeting at a corner: three patches, the creases and corner features.
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  vcm::Points points(6000, 3);
  for (int i = 0; i < 6000; ++i) {
    const double u = unit(generator), v = unit(generator);
    if (i % 3 == 0) points.row(i) << 0.0, u, v;
    else if (i % 3 == 1) points.row(i) << u, 0.0, v;
    else points.row(i) << u, v, 0.0;
  }
  const vcm::SegmentedCloud segmented = vcm::segment(points, vcm::EstimateOptions{}, vcm::PatchOptions{});
  EXPECT_EQ(segmented.segmentation.cluster_count, 3);
  EXPECT_GT(segmented.estimates.edge.sum(), 0);
  EXPECT_DOUBLE_EQ(segmented.distance_cap, 5.0 * segmented.estimates.convolution_radius);
  EXPECT_EQ(vcm::segment_columns(segmented).back().name, "label");
}

}  // namespace

namespace {

// The table from estimates handed over (the CLI's write) is the table from a copy, and the
// arrays are freed.
TEST(EstimateTable, FromEstimatesHandedOverIsTheSameTable) {
  const vcm::Points points = unit_sphere(1500, 41);
  vcm::Estimates estimates = vcm::estimate(points, {.raw_vcm = true});
  const Eigen::MatrixXd copied = vcm::estimate_table(points, estimates);
  const Eigen::MatrixXd handed_over = vcm::estimate_table(points, std::move(estimates));
  EXPECT_EQ(copied, handed_over);
  EXPECT_EQ(estimates.normals.size(), 0);  // NOLINT(bugprone-use-after-move): the contract under test
  EXPECT_EQ(estimates.raw_vcm.size(), 0);
  EXPECT_EQ(estimates.edge.size(), 0);
}

}  // namespace
