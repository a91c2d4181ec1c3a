// tests/cli/estimate_command_test.cpp — the `vcm estimate` contract (conventions.md): fields,
// exit codes, one-line messages naming the file/line/parameter, and never a partial output.
#include <gtest/gtest.h>

#include "support/run_cli.h"
#include <sys/wait.h>
#include <unistd.h>

#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/features.h"
#include "vcm/io/read_point_cloud.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using vcm::testing::RunResult;
using vcm::testing::run_vcm;

class EstimateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string write_file(const std::string& name, const std::string& content) {
    const fs::path path = folder_ / name;
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
  }
  std::string sphere_xyz(int count) {
    std::mt19937 generator(3);
    std::normal_distribution<double> normal;
    std::ostringstream text;
    text.precision(17);
    for (int i = 0; i < count; ++i) {
      double x = normal(generator), y = normal(generator), z = normal(generator);
      const double n = std::sqrt(x * x + y * y + z * z);
      text << x / n << ' ' << y / n << ' ' << z / n << '\n';
    }
    return write_file("sphere.xyz", text.str());
  }
  bool folder_has_only(const std::vector<std::string>& names) {
    std::size_t count = 0;
    for (const auto& entry : fs::directory_iterator(folder_)) {
      ++count;
      if (std::find(names.begin(), names.end(), entry.path().filename().string()) == names.end()) return false;
    }
    return count == names.size();
  }
  fs::path folder_;
};

TEST_F(EstimateCommand, WritesTheContractFieldsInInputOrder) {
  const std::string input = sphere_xyz(2000);
  const std::string output = (folder_ / "out.csv").string();
  const RunResult result = run_vcm("estimate " + input + " -o " + output + " --raw-vcm -r 0.15 -R 0.5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream file(output);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header,
            "x,y,z,nx,ny,nz,l1,l2,l3,edge_score,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,mean_abs_curvature,edge,ex,ey,ez,"
            "corner,boundary,vxx,vxy,vxz,vyy,vyz,vzz");
  std::ifstream original(input);
  int rows = 0;
  std::string line;
  while (std::getline(file, line)) {
    double x, y, z, nx, ny, nz;
    char comma;
    std::istringstream row(line);
    row >> x >> comma >> y >> comma >> z >> comma >> nx >> comma >> ny >> comma >> nz;
    double ox, oy, oz;
    original >> ox >> oy >> oz;
    ASSERT_EQ(x, ox);  // input order, positions as read
    ASSERT_EQ(z, oz);
    EXPECT_GT(nx * x + ny * y + nz * z, 0.99);  // outward unit normal on the sphere
    ++rows;
  }
  EXPECT_EQ(rows, 2000);
  EXPECT_TRUE(folder_has_only({"sphere.xyz", "out.csv"}));
}

TEST_F(EstimateCommand, PrintsDerivedRadii) {
  const RunResult result = run_vcm("estimate " + sphere_xyz(500) + " -o " + (folder_ / "out.ply").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("convolution radius r = "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("offset radius R = "), std::string::npos) << result.output;
}

// The default R is min(r, the radius holding ~50 samples) (docs/method.md, "Default radii"):
// r itself without -r, the 50-sample radius below a larger -r; 2r with --robust.
TEST_F(EstimateCommand, DefaultOffsetRadiusIsTheSmallerOfRAndFiftySamples) {
  const std::string input = sphere_xyz(3000);
  const double fifty = vcm::suggest_radii(vcm::read_point_cloud(input).positions).convolution_radius;
  const auto printed_R = [&](const std::string& options) {
    const RunResult result = run_vcm("estimate " + input + " -o " + (folder_ / "out.ply").string() + " " + options);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    const std::string key = "offset radius R = ";
    const std::size_t at = result.output.find(key);
    EXPECT_NE(at, std::string::npos) << result.output;
    return at == std::string::npos ? 0.0 : std::stod(result.output.substr(at + key.size()));
  };
  EXPECT_NEAR(printed_R(""), fifty, 1e-5 * fifty);
  EXPECT_NEAR(printed_R("-r " + std::to_string(3 * fifty)), fifty, 1e-5 * fifty);
  EXPECT_NEAR(printed_R("-r " + std::to_string(0.5 * fifty)), 0.5 * fifty, 1e-5 * fifty);
  EXPECT_NEAR(printed_R("-r " + std::to_string(fifty) + " --robust 10"), 2 * fifty, 1e-5 * fifty);
}

// The warnings say why the output is not to be trusted: a ball of a few points, or a cloud that
// comes out mostly as sharp edges (here the paper's test with R just above r on a sparse sphere,
// where every cell's cross-section scores like a crease); a well-sampled default run has none.
TEST_F(EstimateCommand, WarnsOnSparseBallsAndMostlyEdgeOutput) {
  const std::string input = sphere_xyz(3000);
  const RunResult sparse = run_vcm("estimate " + input + " -o " + (folder_ / "a.ply").string() + " -r 0.06");
  ASSERT_EQ(sparse.exit_code, 0) << sparse.output;
  EXPECT_NE(sparse.output.find("warning: B(p, r) holds"), std::string::npos) << sparse.output;
  const RunResult edges = run_vcm("estimate " + input + " -o " + (folder_ / "b.ply").string() + " -r 0.15 -R 0.16");
  ASSERT_EQ(edges.exit_code, 0) << edges.output;
  EXPECT_NE(edges.output.find("of the points are flagged as sharp edges"), std::string::npos) << edges.output;
  const RunResult plain = run_vcm("estimate " + input + " -o " + (folder_ / "c.ply").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(plain.output.find("warning"), std::string::npos) << plain.output;
  // The Monte-Carlo method warns alike (its default R = 10 r, the paper's regime).
  const RunResult monte_carlo = run_vcm("estimate " + input + " -o " + (folder_ / "d.ply").string() +
                                        " --method monte-carlo -r 0.15 -R 0.16");
  ASSERT_EQ(monte_carlo.exit_code, 0) << monte_carlo.output;
  EXPECT_NE(monte_carlo.output.find("of the points are flagged as sharp edges"), std::string::npos) << monte_carlo.output;
  const RunResult sparse_monte_carlo = run_vcm("estimate " + input + " -o " + (folder_ / "e.ply").string() +
                                               " --method monte-carlo -r 0.06");
  ASSERT_EQ(sparse_monte_carlo.exit_code, 0) << sparse_monte_carlo.output;
  EXPECT_NE(sparse_monte_carlo.output.find("warning: B(p, r) holds"), std::string::npos) << sparse_monte_carlo.output;
}

// The radii are derived from the cloud in input order (the pipeline itself runs on a sorted
// copy): the printed r is suggest_radii's on the file as read, which `vcm segment` also uses for
// its μ. 3000 points, so that suggest_radii samples every third row.
TEST_F(EstimateCommand, DerivedRadiiComeFromTheInputOrder) {
  const std::string input = sphere_xyz(3000);
  const RunResult result = run_vcm("estimate " + input + " -o " + (folder_ / "out.ply").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string key = "convolution radius r = ";
  const std::size_t at = result.output.find(key);
  ASSERT_NE(at, std::string::npos) << result.output;
  const double printed = std::stod(result.output.substr(at + key.size()));
  const double expected = vcm::suggest_radii(vcm::read_point_cloud(input).positions).convolution_radius;
  EXPECT_NEAR(printed, expected, 1e-5 * expected) << result.output;
}

struct BadCase {
  const char* name;
  const char* file_name;
  const char* content;
  const char* arguments;  // after "estimate INPUT -o OUT"
  int exit_code;
  const char* message;    // must appear in the output
};

TEST_F(EstimateCommand, BadInputGivesMessageExitCodeAndNoOutput) {
  const BadCase cases[] = {
      {"missing file", nullptr, nullptr, "", 2, "cannot open"},
      {"wrong PLY header", "bad.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nend_header\n1\n2\n3\n4\n", "", 2, "bad.ply"},
      {"truncated body", "short.xyz", "0 0 0\n1 0 0\n0 1", "", 2, "short.xyz:3"},
      {"non-numeric token", "word.xyz", "0 0 0\n1 0 0\n0 abc 0\n0 0 1\n", "", 2, "word.xyz:3"},
      {"NaN coordinate", "nan.xyz", "0 0 0\n1 0 0\n0 nan 0\n0 0 1\n", "", 2, "nan.xyz:3"},
      {"Inf coordinate", "inf.xyz", "0 0 0\n1 0 0\n0 1 0\ninf 0 1\n", "", 2, "inf.xyz:4"},
      {"three points", "three.xyz", "0 0 0\n1 0 0\n0 1 0\n", "", 2, "three.xyz"},
      {"zero offset radius", "ok.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "--offset-radius 0", 1, "--offset-radius"},
      {"negative convolution radius", "ok.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "--convolution-radius -2", 1, "--convolution-radius"},
      {"unknown kernel", "ok.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "--kernel gauss", 1, "--kernel"},
  };
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.name);
    const std::string input = bad.file_name ? write_file(bad.file_name, bad.content) : (folder_ / "absent.xyz").string();
    const std::string output = (folder_ / "out.ply").string();
    const RunResult result = run_vcm("estimate " + input + " -o " + output + " " + bad.arguments);
    EXPECT_EQ(result.exit_code, bad.exit_code) << result.output;
    EXPECT_NE(result.output.find(bad.message), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(output));
    for (const auto& entry : fs::directory_iterator(folder_))
      EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
    if (bad.file_name) fs::remove(input);
  }
}

TEST_F(EstimateCommand, UnwritableOutputExitsThree) {
  const std::string input = sphere_xyz(100);
  const RunResult result = run_vcm("estimate " + input + " -o " + (folder_ / "no" / "such" / "out.ply").string());
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("cannot write"), std::string::npos) << result.output;
}

TEST_F(EstimateCommand, UsageErrorsExitOne) {
  EXPECT_EQ(run_vcm("").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate a.xyz -o out.txt").exit_code, 1);  // output must be .ply or .csv
  const RunResult help = run_vcm("estimate --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* option : {"--offset-radius", "--convolution-radius", "--kernel", "--k", "--threads", "--raw-vcm", "--ascii",
                             "--threshold", "--min-angle", "--edges-only", "--normals-only"})
    EXPECT_NE(help.output.find(option), std::string::npos) << option;
  EXPECT_NE(help.output.find("=30"), std::string::npos) << "--min-angle prints its default";
}

// Reads a CSV written by `vcm estimate` into named columns.
std::map<std::string, std::vector<double>> read_columns(const std::string& path) {
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  std::vector<std::string> names;
  std::istringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(file, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t k = 0; k < names.size() && std::getline(row, cell, ','); ++k) columns[names[k]].push_back(std::stod(cell));
  }
  return columns;
}

// The curvature and feature fields obey their definitions (conventions.md) row by row: on a
// closed sphere there is no border, so edge = (edge_score >= T) with T printed on stderr.
TEST_F(EstimateCommand, CurvatureAndFeatureFieldsFollowTheirDefinitions) {
  const std::string input = sphere_xyz(6000);
  const std::string output = (folder_ / "out.csv").string();
  const RunResult result = run_vcm("estimate " + input + " -o " + output + " -r 0.2 -R 0.5 --threshold 0.018");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("threshold T = 0.018 "), std::string::npos) << result.output;
  auto c = read_columns(output);
  ASSERT_EQ(c["k1"].size(), 6000u);
  double mean_k = 0.0;
  int edges = 0;
  for (std::size_t i = 0; i < 6000; ++i) {
    SCOPED_TRACE(i);
    ASSERT_GE(c["k1"][i], c["k2"][i]);
    ASSERT_GE(c["k2"][i], 0.0);
    ASSERT_DOUBLE_EQ(c["mean_abs_curvature"][i], c["k1"][i] + c["k2"][i]);
    const Eigen::Vector3d n(c["nx"][i], c["ny"][i], c["nz"][i]), d1(c["d1x"][i], c["d1y"][i], c["d1z"][i]),
        d2(c["d2x"][i], c["d2y"][i], c["d2z"][i]), e(c["ex"][i], c["ey"][i], c["ez"][i]);
    ASSERT_NEAR(d1.norm(), 1.0, 1e-9);
    ASSERT_NEAR(d2.norm(), 1.0, 1e-9);
    ASSERT_NEAR(e.norm(), 1.0, 1e-9);
    ASSERT_NEAR(d1.dot(d2), 0.0, 1e-9);
    ASSERT_LT(std::abs(d1.dot(n)), 0.05);  // tangent to the sphere
    ASSERT_EQ(c["edge"][i], c["edge_score"][i] >= 0.018 ? 1.0 : 0.0);
    ASSERT_EQ(c["boundary"][i], 0.0);
    ASSERT_TRUE(c["corner"][i] == 0.0 || c["edge"][i] == 1.0);
    mean_k += 0.5 * (c["k1"][i] + c["k2"][i]) / 6000;
    edges += c["edge"][i] == 1.0;
  }
  EXPECT_NEAR(mean_k, 1.0, 0.05);  // unit sphere; the accuracy itself is tested in tests/estimate
  EXPECT_GT(edges, 0) << "T = 0.018 lies inside the spread of this sparse sphere's scores (cell cross-sections add ~0.008), so both values occur";
  EXPECT_LT(edges, 6000);
}

// A smooth closed surface at the defaults: no point is a sharp edge, a corner or a border.
TEST_F(EstimateCommand, SmoothSphereHasNoFeaturesAtTheDefaults) {
  const std::string output = (folder_ / "s.csv").string();
  const RunResult result = run_vcm("estimate " + sphere_xyz(5000) + " -o " + output);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto c = read_columns(output);
  double edges = 0, corners = 0, borders = 0;
  for (std::size_t i = 0; i < c.at("edge").size(); ++i) edges += c.at("edge")[i], corners += c.at("corner")[i], borders += c.at("boundary")[i];
  EXPECT_LT(edges, 0.01 * 5000) << result.output;
  EXPECT_LT(corners, 0.01 * 5000);
  EXPECT_LT(borders, 0.01 * 5000);
}

TEST_F(EstimateCommand, MinAngleSetsTheThreshold) {
  const std::string input = sphere_xyz(500);
  // R > r: the paper's test on the VCM (§7.2.1), T = (α − sin α)/(2α).
  const RunResult by_angle =
      run_vcm("estimate " + input + " -o " + (folder_ / "a.ply").string() + " -r 0.3 -R 0.6 --min-angle 10");
  ASSERT_EQ(by_angle.exit_code, 0) << by_angle.output;
  EXPECT_NE(by_angle.output.find("threshold T = 0.00253"), std::string::npos) << by_angle.output;
  const RunResult by_default =
      run_vcm("estimate " + input + " -o " + (folder_ / "b.ply").string() + " -r 0.3 -R 0.6 --edges-only");
  ASSERT_EQ(by_default.exit_code, 0) << by_default.output;
  EXPECT_NE(by_default.output.find("threshold T = 0.0225352 (from --min-angle 30 deg)"), std::string::npos) << by_default.output;
  EXPECT_NE(by_default.output.find("edges only"), std::string::npos) << by_default.output;
  // The default R <= r: the cells' axes, thresholds from the same angle (features.h).
  const RunResult axes = run_vcm("estimate " + input + " -o " + (folder_ / "d.ply").string() + " --min-angle 10");
  ASSERT_EQ(axes.exit_code, 0) << axes.output;
  EXPECT_NE(axes.output.find("sharp features from the cells' axes at r and r/2 (R <= r): creases of external angle >= 10 deg"),
            std::string::npos) << axes.output;
  char expected[64];
  std::snprintf(expected, sizeof expected, "threshold %.4g on (l2-l3)/sum", vcm::axis_threshold_for_angle(10.0 * M_PI / 180.0));
  EXPECT_NE(axes.output.find(expected), std::string::npos) << axes.output;
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + (folder_ / "c.ply").string() + " --min-angle 10 --threshold 0.1").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + (folder_ / "c.ply").string() + " --min-angle 0").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + (folder_ / "c.ply").string() + " --threshold -1").exit_code, 1);
}

}  // namespace

namespace {

// --robust K runs the δ-VCM (robust_vcm.h) and keeps the output contract; with a quarter of the
// points as outliers in the sphere's bounding box its normals on the sphere beat the plain run's.
// Both runs write the normals of the reweighted quadric fit in their VCM's frame
// (height_fit_curvature.h), which itself discards the outliers of B(p, r): both stay within 1.5°,
// and the δ-VCM's frame still helps.
TEST_F(EstimateCommand, RobustOptionResistsOutliers) {
  std::mt19937 generator(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  std::ostringstream text;
  text.precision(17);
  const int inliers = 1600, outliers = 400;
  for (int i = 0; i < inliers; ++i) {
    double x = normal(generator), y = normal(generator), z = normal(generator);
    const double n = std::sqrt(x * x + y * y + z * z);
    text << x / n << ' ' << y / n << ' ' << z / n << '\n';
  }
  for (int i = 0; i < outliers; ++i) text << box(generator) << ' ' << box(generator) << ' ' << box(generator) << '\n';
  const std::string input = write_file("noisy.xyz", text.str());
  // Mean angle (degrees) between the written normals and the radial direction on the inliers.
  auto mean_error = [&](const std::string& options, const std::string& name) {
    const std::string output = (folder_ / name).string();
    const RunResult result = run_vcm("estimate " + input + " -o " + output + " -R 0.25 -r 0.2 " + options);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    const auto columns = read_columns(output);
    double sum = 0.0;
    for (int i = 0; i < inliers; ++i) {
      const Eigen::Vector3d p(columns.at("x")[i], columns.at("y")[i], columns.at("z")[i]);
      const Eigen::Vector3d n(columns.at("nx")[i], columns.at("ny")[i], columns.at("nz")[i]);
      sum += std::acos(std::min(1.0, std::abs(n.dot(p.normalized())))) * 180.0 / M_PI;
    }
    return std::pair{sum / inliers, result.output};
  };
  const auto [plain, plain_log] = mean_error("", "plain.csv");
  const auto [robust, robust_log] = mean_error("--robust 20", "robust.csv");
  std::printf("[estimate --robust] 1600 sphere + 400 box outliers: mean normal error plain %.2f deg, --robust 20 %.2f deg\n",
              plain, robust);
  EXPECT_NE(robust_log.find("delta-VCM"), std::string::npos) << robust_log;
  EXPECT_LT(robust, plain);
  EXPECT_LT(plain, 1.5);
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + (folder_ / "x.csv").string() + " --robust 1").exit_code, 1);
}

}  // namespace

// --normals-only stops after the eigen-analysis and the fit: the core columns (and V(p) with
// --raw-vcm), with the same values as the full run, which computes them the same way before
// going on (the normals of edge points excepted).
TEST_F(EstimateCommand, NormalsOnlyWritesTheCoreFieldsOfTheFullRun) {
  const std::string input = sphere_xyz(1500);
  const std::string full_output = (folder_ / "full.csv").string(), core_output = (folder_ / "core.csv").string();
  const RunResult full = run_vcm("estimate " + input + " -o " + full_output + " --raw-vcm -r 0.2 -R 0.5");
  const RunResult core = run_vcm("estimate " + input + " -o " + core_output + " --raw-vcm -r 0.2 -R 0.5 --normals-only");
  ASSERT_EQ(full.exit_code, 0) << full.output;
  ASSERT_EQ(core.exit_code, 0) << core.output;
  std::ifstream file(core_output);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header, "x,y,z,nx,ny,nz,l1,l2,l3,edge_score,vxx,vxy,vxz,vyy,vyz,vzz");
  EXPECT_EQ(core.output.find("curvatures and features"), std::string::npos) << core.output;
  const auto full_columns = read_columns(full_output), core_columns = read_columns(core_output);
  ASSERT_EQ(core_columns.size(), 16u);
  // The full run refits the normals of its edge points on their own face (crease_normals.h);
  // --normals-only, which finds no edges, writes the fit's normals there.
  const std::vector<double>& edge = full_columns.at("edge");
  for (const auto& [name, values] : core_columns) {
    ASSERT_EQ(values.size(), 1500u) << name;
    if (name == "nx" || name == "ny" || name == "nz") {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (edge[i] == 0.0) EXPECT_EQ(values[i], full_columns.at(name)[i]) << name << " row " << i;
    } else {
      EXPECT_EQ(values, full_columns.at(name)) << name;
    }
  }
  const std::string other = (folder_ / "other.csv").string();
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + other + " --normals-only --threshold 0.1").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate " + input + " -o " + other + " --normals-only --edges-only").exit_code, 1);
  const RunResult monte_carlo = run_vcm("estimate " + input + " -o " + other + " --normals-only --method monte-carlo");
  EXPECT_EQ(monte_carlo.exit_code, 1);
  EXPECT_NE(monte_carlo.output.find("--normals-only"), std::string::npos) << monte_carlo.output;
  EXPECT_FALSE(fs::exists(other));
}

// --tile-points: the same estimates as one piece (tests/pipeline/tiles_test.cpp has the cases),
// the tile count and halo on stderr, and the options a tiled run cannot take refused.
namespace {

// Two outputs for the same sphere: the same rows in input order, every column within 1e-9 of its
// scale. A sphere's d1, d2 are undetermined (k1 = k2) and it has no crease for e3: not compared.
void expect_same_sphere_estimates(const std::string& whole, const std::string& other) {
  const vcm::PointCloud a = vcm::read_point_cloud(whole), b = vcm::read_point_cloud(other);
  ASSERT_EQ(a.extra_names, b.extra_names);
  ASSERT_EQ(a.extra_values.rows(), b.extra_values.rows());
  EXPECT_EQ(a.positions, b.positions);  // input order
  for (Eigen::Index column = 0; column < a.extra_values.cols(); ++column) {
    const std::string& name = a.extra_names[static_cast<std::size_t>(column)];
    if (name.starts_with("d1") || name.starts_with("d2") || name == "ex" || name == "ey" || name == "ez") continue;
    const double scale = std::max(a.extra_values.col(column).cwiseAbs().maxCoeff(), 1e-300);
    EXPECT_LE((a.extra_values.col(column) - b.extra_values.col(column)).cwiseAbs().maxCoeff(), 1e-9 * scale) << name;
  }
}

}  // namespace

TEST_F(EstimateCommand, TilePointsGivesTheInCoreEstimatesAndSaysSo) {
  const std::string input = sphere_xyz(6000);
  const std::string whole = (folder_ / "whole.csv").string(), tiled = (folder_ / "tiled.csv").string();
  const RunResult in_core = run_vcm("estimate " + input + " -o " + whole);
  ASSERT_EQ(in_core.exit_code, 0) << in_core.output;
  const RunResult in_tiles = run_vcm("estimate " + input + " -o " + tiled + " --tile-points 1000");
  ASSERT_EQ(in_tiles.exit_code, 0) << in_tiles.output;
  EXPECT_NE(in_tiles.output.find(" tiles, halo "), std::string::npos) << in_tiles.output;
  EXPECT_EQ(in_core.output.find(" tiles, halo "), std::string::npos) << in_core.output;
  expect_same_sphere_estimates(whole, tiled);
  const RunResult refused = run_vcm("estimate " + input + " -o " + tiled + " --tile-points 1000 --robust 10");
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("--tile-points is available with --method exact in 3D"), std::string::npos) << refused.output;
}

// --max-memory: a cloud whose one-piece run would exceed the budget runs in tiles and peaks
// within SIZE + 64 MiB (peak resident set measured by /usr/bin/time); a budget too small for the
// whole cloud's coordinates and estimates, or not a size, is a usage error naming the option.
// AddressSanitizer's shadow memory and quarantine multiply a program's resident set: the peak
// bound holds for the program as built for users, not under it.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST_F(EstimateCommand, MaxMemoryTilesTheCloudToFitTheBudget) {
  if (!fs::exists("/usr/bin/time")) GTEST_SKIP() << "/usr/bin/time (Debian package time) is not installed";
  const std::string input = sphere_xyz(150000);
  const std::string output = (folder_ / "out.ply").string();
  const RunResult run = run_vcm("estimate " + input + " -o " + output + " --max-memory 100M", "/usr/bin/time -f 'peak_kb %M' ");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("(--max-memory): tiles of at most"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(" tiles, halo "), std::string::npos) << run.output;
  const std::size_t at = run.output.rfind("peak_kb ");
  ASSERT_NE(at, std::string::npos) << run.output;
  const double peak_mib = std::stod(run.output.substr(at + 8)) / 1024.0;
  if (!kAddressSanitizer) EXPECT_LE(peak_mib, 100.0 + 64.0) << run.output;
  std::printf("[ memory   ] 150k points, --max-memory 100M: peak %.0f MiB\n", peak_mib);

  const RunResult too_small = run_vcm("estimate " + input + " -o " + output + " --max-memory 20M");
  EXPECT_EQ(too_small.exit_code, 1) << too_small.output;
  EXPECT_NE(too_small.output.find("--max-memory 20 MiB is too small: out of core, tiles of at least 10000 points need about"),
            std::string::npos)
      << too_small.output;
  const RunResult not_a_size = run_vcm("estimate " + input + " -o " + output + " --max-memory 12X");
  EXPECT_EQ(not_a_size.exit_code, 1) << not_a_size.output;
  EXPECT_NE(not_a_size.output.find("--max-memory: expected a size such as 96M"), std::string::npos) << not_a_size.output;
  const RunResult robust = run_vcm("estimate " + input + " -o " + output + " --max-memory 1G --robust 10");
  EXPECT_EQ(robust.exit_code, 1) << robust.output;
}

// --out-of-core: the cloud streamed through files in --temp-dir gives the in-core estimates, says
// its tiles and halo, and leaves no temporary file; for an input read whole it is a usage error.
TEST_F(EstimateCommand, OutOfCoreGivesTheInCoreEstimatesAndLeavesNothing) {
  const std::string input = sphere_xyz(6000);
  const std::string whole = (folder_ / "whole.ply").string(), streamed = (folder_ / "streamed.ply").string();
  fs::create_directory(folder_ / "scratch");
  const RunResult in_core = run_vcm("estimate " + input + " -o " + whole);
  ASSERT_EQ(in_core.exit_code, 0) << in_core.output;
  const RunResult out_of_core =
      run_vcm("estimate " + input + " -o " + streamed + " --out-of-core --tile-points 1000 --temp-dir " + (folder_ / "scratch").string());
  ASSERT_EQ(out_of_core.exit_code, 0) << out_of_core.output;
  EXPECT_NE(out_of_core.output.find("out of core (--out-of-core), tiles of at most 1000 points"), std::string::npos) << out_of_core.output;
  EXPECT_NE(out_of_core.output.find(" tiles, halo "), std::string::npos) << out_of_core.output;
  expect_same_sphere_estimates(whole, streamed);
  EXPECT_TRUE(fs::is_empty(folder_ / "scratch"));
  EXPECT_TRUE(folder_has_only({"sphere.xyz", "whole.ply", "streamed.ply", "scratch"}));

  const std::string off = write_file("cloud.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  const RunResult whole_read = run_vcm("estimate " + off + " -o " + streamed + " --out-of-core");
  EXPECT_EQ(whole_read.exit_code, 1) << whole_read.output;
  EXPECT_NE(whole_read.output.find("--out-of-core reads PLY (binary: without list properties before or in the vertices)"), std::string::npos) << whole_read.output;
  const RunResult knn = run_vcm("estimate " + input + " -o " + streamed + " --out-of-core --kernel knn");
  EXPECT_EQ(knn.exit_code, 1) << knn.output;
  const RunResult no_folder = run_vcm("estimate " + input + " -o " + streamed + " --out-of-core --temp-dir " + (folder_ / "none").string());
  EXPECT_EQ(no_folder.exit_code, 1) << no_folder.output;
}

// --max-memory below what the whole cloud's coordinates and estimates need goes out of core, and
// the peak stays within SIZE + 64 MiB (outside AddressSanitizer, as above).
TEST_F(EstimateCommand, MaxMemoryGoesOutOfCoreWhenTheCloudDoesNotFit) {
  if (!fs::exists("/usr/bin/time")) GTEST_SKIP() << "/usr/bin/time (Debian package time) is not installed";
  const std::string input = sphere_xyz(250000);
  const std::string output = (folder_ / "out.ply").string();
  const RunResult run =
      run_vcm("estimate " + input + " -o " + output + " --max-memory 96M --normals-only", "/usr/bin/time -f 'peak_kb %M' ");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("more than 96 MiB (--max-memory): out of core"), std::string::npos) << run.output;
  const std::size_t at = run.output.rfind("peak_kb ");
  ASSERT_NE(at, std::string::npos) << run.output;
  const double peak_mib = std::stod(run.output.substr(at + 8)) / 1024.0;
  if (!kAddressSanitizer) EXPECT_LE(peak_mib, 96.0 + 64.0) << run.output;
  std::printf("[ memory   ] 250k points out of core, --max-memory 96M: peak %.0f MiB\n", peak_mib);
  EXPECT_EQ(vcm::read_point_cloud(output).positions, vcm::read_point_cloud(input).positions);  // input order
  EXPECT_TRUE(folder_has_only({"sphere.xyz", "out.ply"}));
}

// SIGTERM (as Ctrl-C's SIGINT) during a run, in memory or out of core: exit 130, no output, no
// temporary file.
TEST_F(EstimateCommand, InterruptedRunsLeaveNothing) {
  const std::string input = sphere_xyz(100000);
  const std::string output = (folder_ / "out.ply").string();
  const std::string log = (folder_ / "run.log").string();
  for (const std::string options : {"", " --out-of-core --tile-points 20000"}) {
    // The signal once the run has printed its first line (its handler is installed by then, however
    // slow the start under a sanitizer), within 30 s.
    const RunResult run = run_vcm("estimate " + input + " -o " + output + options + " > " + log + " 2>&1 & pid=$!; " +
                                  "for i in $(seq 600); do grep -q '^\\[vcm\\] ' " + log + " && break; sleep 0.05; done; " +
                                  "kill -TERM $pid; wait $pid; echo exit=$?; cat " + log + "; true ");
    EXPECT_NE(run.output.find("exit=130"), std::string::npos) << options << run.output;
    EXPECT_NE(run.output.find("interrupted: no output written, temporary files removed"), std::string::npos) << run.output;
    EXPECT_TRUE(folder_has_only({"sphere.xyz", "run.log"})) << options;
  }
}
