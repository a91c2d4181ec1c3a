// tests/robustness/degenerate_input_test.cpp — clouds that break general position: duplicates
// (exact and 1e-12 apart), coplanar, collinear and co-spherical points, 1 to 4 points, a cloud
// 1e-9 wide, coordinates around 1e7, and radii whose R⁵ leaves the double range. The whole chain
// (compute_vcm → convolve → analyze) must give finite values with the documented meaning, through
// the library and through the `vcm estimate` binary (which must also never crash or hang).
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"

#include "robustness/cli_runner.h"
#include "support/shapes.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

namespace fs = std::filesystem;

double relative_error(const Covariance& value, const Covariance& expected) {
  return (value - expected).norm() / expected.norm();
}

/// The three stages of `vcm estimate`, with both cell methods agreeing.
struct Chain {
  CovarianceList vcm, convolved;
  Analysis analysis;
};

Chain run_chain(const Points& points, double offset_radius, double convolution_radius,
                CellMethod method = CellMethod::Delaunay) {
  Chain chain;
  chain.vcm = compute_vcm(points, offset_radius, {.cell_method = method});
  chain.convolved = convolve(points, chain.vcm, convolution_radius);
  chain.analysis = analyze(points, chain.convolved);
  return chain;
}

/// Every number finite, every matrix symmetric PSD (to rounding), every direction a unit vector,
/// every score in [0, 1/2] (l2 ≤ trace/2 since l1 ≥ l2): what "never NaN" means here.
void expect_finite_and_meaningful(const Chain& chain) {
  for (std::size_t i = 0; i < chain.vcm.size(); ++i) {
    for (const Covariance* m : {&chain.vcm[i], &chain.convolved[i]}) {
      ASSERT_TRUE(m->allFinite()) << i;
      EXPECT_EQ(*m, m->transpose()) << i;
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Covariance>(*m).eigenvalues().minCoeff(), -1e-12 * m->norm()) << i;
    }
  }
  const Analysis& a = chain.analysis;
  ASSERT_TRUE(a.eigenvalues.allFinite() && a.normals.allFinite() && a.edge_directions.allFinite() &&
              a.edge_scores.allFinite());
  for (Eigen::Index i = 0; i < a.normals.rows(); ++i) {
    EXPECT_NEAR(a.normals.row(i).norm(), 1.0, 1e-12) << i;
    EXPECT_NEAR(a.edge_directions.row(i).norm(), 1.0, 1e-12) << i;
    EXPECT_GE(a.edge_scores[i], 0.0) << i;
    EXPECT_LE(a.edge_scores[i], 0.5 + 1e-12) << i;
  }
}

void expect_methods_agree(const Points& points, double offset_radius) {
  const CovarianceList delaunay = compute_vcm(points, offset_radius, {.cell_method = CellMethod::Delaunay});
  const CovarianceList certified = compute_vcm(points, offset_radius, {.cell_method = CellMethod::Certified});
  for (std::size_t i = 0; i < delaunay.size(); ++i) EXPECT_LT(relative_error(delaunay[i], certified[i]), 1e-9) << i;
}

// ---------------------------------------------------------------------------------------------
// Duplicates

// Exact copies are one Voronoi site, each copy receiving an equal share (voronoi_covariance.h):
// the convolved VCM at a copy is the one of the cloud without copies, to rounding.
TEST(DegenerateInput, ExactDuplicatesShareOneCell) {
  const Points unique = testing::sphere_points(600, 1.0, 31);
  Points doubled(2 * unique.rows() + 50, 3);
  doubled << unique, unique, unique.topRows(50);  // every point twice, the first 50 three times
  for (const CellMethod method : {CellMethod::Delaunay, CellMethod::Certified}) {
    SCOPED_TRACE(method == CellMethod::Delaunay ? "Delaunay cells" : "certified cells");
    const Chain once = run_chain(unique, 0.4, 0.25, method);
    const Chain copies = run_chain(doubled, 0.4, 0.25, method);
    expect_finite_and_meaningful(copies);
    for (Eigen::Index row = 0; row < doubled.rows(); ++row) {
      const auto i = static_cast<std::size_t>(row);
      const auto original = static_cast<std::size_t>(row % unique.rows());
      const double shares = original < 50 ? 3.0 : 2.0;
      EXPECT_LT(relative_error(shares * copies.vcm[i], once.vcm[original]), 1e-14) << row;
      EXPECT_LT(relative_error(copies.convolved[i], once.convolved[original]), 1e-12) << row;
      EXPECT_GT(copies.analysis.normals.row(row).dot(once.analysis.normals.row(static_cast<Eigen::Index>(original))), 1.0 - 1e-12) << row;
    }
  }
}

// Copies 1e-12 apart are distinct sites split by a bisector 5e-13 from each: the pair's V sum
// is the merged site's V up to the 1e-12 shift of the centre (relative O(1e-12/R)), and the
// convolution, which sums both, is that of the cloud without the copies.
TEST(DegenerateInput, NearDuplicatesWithinOneEMinusTwelve) {
  const Points unique = testing::sphere_points(600, 1.0, 37);
  std::mt19937 generator(2);
  std::normal_distribution<double> normal;
  Points near(2 * unique.rows(), 3);
  near.topRows(unique.rows()) = unique;
  for (Eigen::Index i = 0; i < unique.rows(); ++i) {
    const Eigen::RowVector3d shift = Eigen::RowVector3d(normal(generator), normal(generator), normal(generator)).normalized();
    near.row(unique.rows() + i) = unique.row(i) + 1e-12 * shift;
    ASSERT_NE(near.row(unique.rows() + i), unique.row(i));  // not rounded back onto the original
  }
  expect_methods_agree(near, 0.4);
  const Chain once = run_chain(unique, 0.4, 0.25);
  const Chain pairs = run_chain(near, 0.4, 0.25);
  expect_finite_and_meaningful(pairs);
  for (Eigen::Index row = 0; row < unique.rows(); ++row) {
    const auto i = static_cast<std::size_t>(row), twin = static_cast<std::size_t>(row + unique.rows());
    EXPECT_LT(relative_error(pairs.vcm[i] + pairs.vcm[twin], once.vcm[i]), 1e-9) << row;
    EXPECT_LT(relative_error(pairs.convolved[i], once.convolved[i]), 1e-9) << row;
    EXPECT_LT(relative_error(pairs.convolved[twin], once.convolved[i]), 1e-9) << row;
  }
}

// ---------------------------------------------------------------------------------------------
// Flat, thin and round clouds

// All points in the plane z = 0.25: the cells are prisms, V's largest axis is z, so the normal
// is ±z away from the border (farther than R + r from it).
TEST(DegenerateInput, CoplanarPointsGiveThePlaneNormal) {
  Points plane = testing::cube_volume_points(3000, 1.0, 41);
  plane.col(2).setConstant(0.25);
  const double R = 0.3, r = 0.15;
  expect_methods_agree(plane.topRows(500), R);
  const Chain chain = run_chain(plane, R, r);
  expect_finite_and_meaningful(chain);
  int interior = 0;
  for (Eigen::Index i = 0; i < plane.rows(); ++i) {
    if (plane.row(i).head<2>().cwiseAbs().maxCoeff() > 1.0 - R - r) continue;
    ++interior;
    EXPECT_GT(std::abs(chain.analysis.normals(i, 2)), 1.0 - 1e-9) << i;
  }
  EXPECT_GT(interior, 500);
}

// Points on a line: V is a slab of the ball, invariant about the line, so l1 = l2 and the normal
// is any unit vector across the line; e3 is the line (the smallest eigenvalue).
TEST(DegenerateInput, CollinearPointsGiveTheLineAsEdgeDirection) {
  const Eigen::RowVector3d direction = Eigen::RowVector3d(1.0, 2.0, -0.5).normalized();
  Points line(400, 3);
  std::mt19937 generator(43);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (Eigen::Index i = 0; i < line.rows(); ++i) line.row(i) = Eigen::RowVector3d(0.5, -1.0, 3.0) + uniform(generator) * direction;
  const double R = 0.2, r = 0.1;
  expect_methods_agree(line, R);
  const Chain chain = run_chain(line, R, r);
  expect_finite_and_meaningful(chain);
  for (Eigen::Index i = 0; i < line.rows(); ++i) {
    const double along = (line.row(i) - Eigen::RowVector3d(0.5, -1.0, 3.0)).dot(direction);
    if (std::abs(along) > 2.0 - R - r) continue;  // away from the two ends
    EXPECT_GT(std::abs(chain.analysis.edge_directions.row(i).dot(direction)), 1.0 - 1e-9) << i;
    EXPECT_LT(std::abs(chain.analysis.normals.row(i).dot(direction)), 1e-6) << i;
  }
}

// Every integer point on the sphere x² + y² + z² = radius²: exactly co-spherical (and many are
// co-circular too), the worst case for a Delaunay triangulation and for the cell clipping.
Points integer_sphere_points(int radius) {
  std::vector<Eigen::RowVector3d> found;
  const long squared = static_cast<long>(radius) * radius;
  for (long x = -radius; x <= radius; ++x) {
    for (long y = -radius; y <= radius; ++y) {
      const long rest = squared - x * x - y * y;
      if (rest < 0) continue;
      const auto z = static_cast<long>(std::llround(std::sqrt(static_cast<double>(rest))));
      if (z * z != rest) continue;
      found.emplace_back(x, y, z);
      if (z != 0) found.emplace_back(x, y, -z);
    }
  }
  Points points(static_cast<Eigen::Index>(found.size()), 3);
  for (std::size_t i = 0; i < found.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = found[i];
  return points;
}

TEST(DegenerateInput, CosphericalPointsGiveRadialNormals) {
  const Points sphere = integer_sphere_points(169);  // 1014 points, about 19 apart
  ASSERT_EQ(sphere.rows(), 1014);
  const double R = 45.0, r = 35.0;
  expect_methods_agree(sphere, R);
  const Chain chain = run_chain(sphere, R, r);
  expect_finite_and_meaningful(chain);
  double worst = 1.0;
  for (Eigen::Index i = 0; i < sphere.rows(); ++i)
    worst = std::min(worst, chain.analysis.normals.row(i).dot(sphere.row(i).normalized()));
  std::printf("[ cospherical ] largest normal error %.2f degrees\n", std::acos(worst) * 180.0 / M_PI);
  EXPECT_GT(worst, std::cos(10.0 * M_PI / 180.0));  // outward and radial, on a coarse uneven sampling
  // With the centre added, every point is co-spherical about it: still finite.
  Points with_centre(sphere.rows() + 1, 3);
  with_centre << sphere, Eigen::RowVector3d::Zero();
  expect_methods_agree(with_centre, R);
  expect_finite_and_meaningful(run_chain(with_centre, R, r));
}

// A cloud 2^-30 ≈ 9.3e-10 wide is the same cloud scaled: V scales as s⁵ (eq. 2.1). A power-of-two
// scale keeps the coordinates exact, so this measures the computation, not the input.
TEST(DegenerateInput, ANanometreWideCloudIsAScaledCloud) {
  const double scale = std::ldexp(1.0, -30);
  const Points unit = testing::sphere_points(800, 1.0, 47);
  const Points tiny = scale * unit;
  const Chain big = run_chain(unit, 0.4, 0.25);
  const Chain small = run_chain(tiny, 0.4 * scale, 0.25 * scale);
  expect_finite_and_meaningful(small);
  const double volume_scale = std::pow(scale, 5);
  for (std::size_t i = 0; i < big.vcm.size(); ++i) {
    EXPECT_LT(relative_error(small.vcm[i] / volume_scale, big.vcm[i]), 1e-12) << i;
    EXPECT_LT(relative_error(small.convolved[i] / volume_scale, big.convolved[i]), 1e-12) << i;
    EXPECT_GT(small.analysis.normals.row(static_cast<Eigen::Index>(i)).dot(big.analysis.normals.row(static_cast<Eigen::Index>(i))), 1.0 - 1e-12);
  }
  expect_methods_agree(tiny, 0.4 * scale);
}

// Around 1e7 the spacing of doubles is 1.9e-9. far = cloud + T is rounded once; near = far − T is
// exact (Sterbenz), so near is the same cloud at the origin, and the 1e-6 bound measures only
// what the computation loses far from the origin. Against the unrounded cloud the difference
// also holds the input's rounding (≈1e-9 relative on a spacing of 0.05): also within 1e-6.
TEST(DegenerateInput, CoordinatesAroundTenMillionGiveTheSameResults) {
  const Eigen::RowVector3d offset(1.0e7, -2.5e7, 3.0e7);
  const Points cloud = testing::sphere_points(1500, 1.0, 53);
  Points far = cloud;
  far.rowwise() += offset;
  Points near = far;
  near.rowwise() -= offset;
  for (const CellMethod method : {CellMethod::Delaunay, CellMethod::Certified}) {
    SCOPED_TRACE(method == CellMethod::Delaunay ? "Delaunay cells" : "certified cells");
    const Chain at_far = run_chain(far, 0.3, 0.2, method);
    const Chain at_near = run_chain(near, 0.3, 0.2, method);
    const Chain unrounded = run_chain(cloud, 0.3, 0.2, method);
    expect_finite_and_meaningful(at_far);
    double worst = 0.0, worst_unrounded = 0.0;
    for (std::size_t i = 0; i < at_far.vcm.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      worst = std::max({worst, relative_error(at_far.vcm[i], at_near.vcm[i]), relative_error(at_far.convolved[i], at_near.convolved[i])});
      worst_unrounded = std::max(worst_unrounded, relative_error(at_far.convolved[i], unrounded.convolved[i]));
      EXPECT_LT((at_far.analysis.eigenvalues.row(row) - at_near.analysis.eigenvalues.row(row)).norm(),
                1e-6 * at_near.analysis.eigenvalues.row(row).norm()) << i;
      EXPECT_GT(at_far.analysis.normals.row(row).dot(at_near.analysis.normals.row(row)), 1.0 - 1e-6) << i;
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_LT(worst_unrounded, 1e-6);
    std::printf("[ far cloud ] worst relative difference: same cloud at the origin %.1e, unrounded %.1e\n", worst,
                worst_unrounded);
  }
}

// ---------------------------------------------------------------------------------------------
// Too few points, and radii out of range

TEST(DegenerateInput, FewerThanFourPointsAreRejectedFourAreComputed) {
  const Points four = (Points(4, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1).finished();
  for (Eigen::Index count = 0; count < 4; ++count) {
    SCOPED_TRACE(count);
    for (const CellMethod method : {CellMethod::Delaunay, CellMethod::Certified}) {
      try {
        (void)compute_vcm(four.topRows(count), 1.0, {.cell_method = method});
        ADD_FAILURE() << "no exception";
      } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("at least 4"), std::string::npos) << error.what();
      }
    }
  }
  expect_methods_agree(four, 1.0);
  expect_finite_and_meaningful(run_chain(four, 1.0, 0.5));
  // Four copies of one point: one site, a quarter of the ball moment (4π/15) R⁵ I each.
  const Points same = Points::Constant(4, 3, 0.5);
  const Chain copies = run_chain(same, 1.0, 0.5);
  expect_finite_and_meaningful(copies);
  for (const Covariance& v : copies.vcm)
    EXPECT_LT(relative_error(4.0 * v, (4.0 * M_PI / 15.0) * Covariance::Identity()), 1e-12);
}

// R⁵ must stay inside the double range (voronoi_covariance.h): beyond it the answer would be inf
// or 0, and NaN downstream, so compute_vcm refuses the radius and says why.
TEST(DegenerateInput, OffsetRadiiWhoseFifthPowerLeavesTheDoubleRangeAreRejected) {
  const Points unit = testing::sphere_points(50, 1.0, 59);
  for (const double scale : {1e-160, 1e150}) {
    SCOPED_TRACE(scale);
    try {
      (void)compute_vcm(scale * unit, 0.4 * scale);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("offset_radius must lie within"), std::string::npos) << error.what();
    }
  }
  for (const double scale : {kSmallestOffsetRadius, kLargestOffsetRadius / 2}) {  // the ends still work
    SCOPED_TRACE(scale);
    expect_finite_and_meaningful(run_chain(scale * unit, scale, 0.6 * scale));
  }
}

// ---------------------------------------------------------------------------------------------
// The same clouds through the binary: exit 0, finite output, one row per point; and fewer than
// four points is an input error (exit 2) that says so.

class DegenerateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm-degenerate-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string write_xyz(const std::string& name, const Points& points) const {
    const std::string path = (folder_ / name).string();
    std::ofstream file(path);
    file.precision(17);
    for (Eigen::Index i = 0; i < points.rows(); ++i) file << points(i, 0) << ' ' << points(i, 1) << ' ' << points(i, 2) << '\n';
    return path;
  }

  /// The contract's columns of one `vcm estimate` output (conventions.md), by name.
  struct Estimates {
    std::map<std::string, std::vector<double>> columns;
    [[nodiscard]] std::size_t rows() const { return columns.count("x") ? columns.at("x").size() : 0; }
  };

  /// Runs estimate (derived radii unless given) and reads the CSV back, checking that every value
  /// of the fields x..edge_score is finite (other fields may be nan where documented).
  Estimates estimate(const std::string& input, const std::vector<std::string>& options = {}) const {
    const std::string output = (folder_ / "out.csv").string();
    std::vector<std::string> arguments{"estimate", input, "-o", output};
    arguments.insert(arguments.end(), options.begin(), options.end());
    const testing::CliRun run = testing::run_vcm(arguments, folder_, 120);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    std::ifstream file(output);
    std::string line;
    std::getline(file, line);
    std::vector<std::string> names;
    std::istringstream header(line);
    for (std::string name; std::getline(header, name, ',');) names.push_back(name);
    Estimates estimates;
    for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score"})
      EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name << " missing in " << line;
    while (std::getline(file, line)) {
      std::istringstream fields(line);
      std::size_t column = 0;
      for (std::string field; std::getline(fields, field, ','); ++column) {
        if (column >= names.size()) break;
        const double value = std::stod(field);
        const std::string& name = names[column];
        if (column < 10) EXPECT_TRUE(std::isfinite(value)) << name << " in " << line;
        estimates.columns[name].push_back(value);
      }
    }
    fs::remove(output);
    return estimates;
  }

  fs::path folder_;
};

TEST_F(DegenerateCli, EveryDegenerateCloudGivesFiniteEstimates) {
  Points plane = testing::cube_volume_points(800, 1.0, 41);
  plane.col(2).setZero();
  Points line(200, 3);
  for (Eigen::Index i = 0; i < line.rows(); ++i) line.row(i) = Eigen::RowVector3d(1.0, 2.0, 3.0) * (0.01 * static_cast<double>(i));
  const Points sphere = integer_sphere_points(65);
  Points copies(600, 3);
  copies << testing::sphere_points(300, 1.0, 3), testing::sphere_points(300, 1.0, 3);
  Points near_copies = copies;
  near_copies.bottomRows(300).array() += 1e-12;
  const Points tiny = 1e-9 * testing::sphere_points(500, 1.0, 7);
  Points far = testing::sphere_points(500, 1.0, 7);
  far.rowwise() += Eigen::RowVector3d(1e7, 1e7, -1e7);
  const Points four = (Points(4, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1).finished();
  const std::pair<const char*, Points> clouds[] = {
      {"coplanar.xyz", plane}, {"collinear.xyz", line}, {"cospherical.xyz", sphere}, {"copies.xyz", copies},
      {"near_copies.xyz", near_copies}, {"tiny.xyz", tiny}, {"far.xyz", far}, {"four.xyz", four},
  };
  for (const auto& [name, points] : clouds) {
    SCOPED_TRACE(name);
    EXPECT_EQ(estimate(write_xyz(name, points)).rows(), static_cast<std::size_t>(points.rows()));
  }
  // Copies only: the radii cannot be derived (exit 1, saying so), but given they work.
  const std::string same = write_xyz("same.xyz", Points::Constant(6, 3, 2.0));
  const testing::CliRun derived = testing::run_vcm({"estimate", same, "-o", (folder_ / "out.csv").string()}, folder_);
  EXPECT_EQ(derived.exit_code, 1) << derived.err;
  EXPECT_NE(derived.err.find("give the radii explicitly"), std::string::npos) << derived.err;
  EXPECT_EQ(estimate(same, {"-R", "1", "-r", "0.5"}).rows(), 6u);
}

TEST_F(DegenerateCli, FarFromTheOriginMatchesAtTheOrigin) {
  const Eigen::RowVector3d offset(1.0e7, -2.5e7, 3.0e7);
  Points far = testing::sphere_points(800, 1.0, 61);
  far.rowwise() += offset;
  Points near = far;
  near.rowwise() -= offset;  // exact: the same cloud
  const Estimates at_far = estimate(write_xyz("far.xyz", far), {"-R", "0.4", "-r", "0.25"});
  const Estimates at_near = estimate(write_xyz("near.xyz", near), {"-R", "0.4", "-r", "0.25"});
  ASSERT_EQ(at_far.rows(), 800u);
  ASSERT_EQ(at_near.rows(), 800u);
  for (std::size_t i = 0; i < at_far.rows(); ++i) {
    for (const char* name : {"nx", "ny", "nz"}) EXPECT_NEAR(at_far.columns.at(name)[i], at_near.columns.at(name)[i], 1e-6) << name << i;
    const double l1 = at_near.columns.at("l1")[i];
    for (const char* name : {"l1", "l2", "l3"}) EXPECT_NEAR(at_far.columns.at(name)[i], at_near.columns.at(name)[i], 1e-6 * l1) << name << i;
  }
}

TEST_F(DegenerateCli, FewerThanFourPointsIsAnInputError) {
  for (int count = 1; count <= 3; ++count) {
    SCOPED_TRACE(count);
    Points points = Points::Zero(count, 3);
    for (int i = 0; i < count; ++i) points(i, i) = 1.0;
    const std::string input = write_xyz("few.xyz", points);
    const testing::CliRun run = testing::run_vcm({"estimate", input, "-o", (folder_ / "out.ply").string()}, folder_);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_EQ(run.err, "vcm: " + input + ": " + std::to_string(count) + " points, at least 4 are needed\n");
    EXPECT_FALSE(fs::exists(folder_ / "out.ply"));
  }
  // A radius whose R⁵ overflows is a bad parameter (exit 1) that says what range is accepted.
  const std::string input = write_xyz("ok.xyz", testing::sphere_points(20, 1.0, 1));
  const testing::CliRun run = testing::run_vcm({"estimate", input, "-o", (folder_ / "out.ply").string(), "-R", "1e100"}, folder_);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("offset_radius must lie within"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(folder_ / "out.ply"));
}

}  // namespace
}  // namespace vcm
