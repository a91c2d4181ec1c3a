// tests/cli/sample_evaluate_test.cpp — the `vcm sample` and `vcm evaluate` contracts
// (conventions.md, docs/ground_truth.md): columns, rows, exit codes, and a sample → estimate →
// evaluate round trip.
#include "support/run_cli.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using vcm::testing::RunResult;
using vcm::testing::run_vcm;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

constexpr const char* kGroundTruthHeader =
    "x,y,z,true_nx,true_ny,true_nz,true_k1,true_k2,true_d1x,true_d1y,true_d1z,true_d2x,true_d2y,"
    "true_d2z,feature_distance,true_ex,true_ey,true_ez,boundary_distance,band";

class SampleEvaluateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm_sample_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  fs::path folder_;
};

TEST_F(SampleEvaluateCommand, EveryShapeWritesTheDocumentedColumns) {
  for (const char* shape : {"icosahedron", "cube", "sphere", "torus", "folded-rectangle", "sincos", "exp",
                            "cylinder-planes"}) {
    SCOPED_TRACE(shape);
    const RunResult result = run_vcm(std::string("sample ") + shape + " -n 200 --noise 0.01 -o " + path("gt.csv"));
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const std::vector<std::string> lines = lines_of(path("gt.csv"));
    ASSERT_EQ(lines.size(), 201u);
    EXPECT_EQ(lines[0], kGroundTruthHeader);
  }
}

TEST_F(SampleEvaluateCommand, BandFeaturesAndMeshes) {
  RunResult result = run_vcm("sample sincos -n 300 --diagonal-band --band-count 100 -o " + path("band.csv"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(lines_of(path("band.csv")).size(), 401u);
  EXPECT_EQ(lines_of(path("band.csv")).back().substr(lines_of(path("band.csv")).back().rfind(',')), ",1");

  result = run_vcm("sample folded-rectangle --angle 10 -n 300 -o " + path("fold.ply") +
                   " --features " + path("fold_features.csv") + " --feature-spacing 0.0625");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<std::string> features = lines_of(path("fold_features.csv"));
  ASSERT_EQ(features.size(), 33u);  // the fold has length 2: 32 pieces of 1/16
  EXPECT_EQ(features[0], "x,y,z,ex,ey,ez");

  std::ofstream(path("tetra.off")) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  result = run_vcm("sample " + path("tetra.off") + " -n 500 --feature-angle 20 -o " + path("tetra.csv"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(lines_of(path("tetra.csv")).size(), 501u);
}

TEST_F(SampleEvaluateCommand, BadArgumentsGiveTheirExitCodes) {
  struct Case {
    std::string arguments;
    int exit_code;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"sample dodecahedron -n 10 -o " + path("a.csv"), 1, "unknown shape 'dodecahedron'"},
      {"sample " + path("missing.off") + " -n 10 -o " + path("a.csv"), 2, "cannot open"},
      {"sample sphere -o " + path("a.csv"), 1, "count"},
      {"sample sphere -n 10 -o " + path("a.txt"), 1, "must end in .ply, .csv, .pcd or .las"},
      {"sample sphere -n 10 --angle 5 -o " + path("a.csv"), 1, "--angle applies to folded-rectangle"},
      {"sample sphere -n 10 --diagonal-band -o " + path("a.csv"), 1, "--diagonal-band"},
      {"sample sphere -n 10 --noise -1 -o " + path("a.csv"), 1, "noise"},
      {"sample folded-rectangle -n 10 --angle 200 -o " + path("a.csv"), 1, "[0, 180)"},
      {"sample sphere -n 10 -o " + path("no/such/folder/a.csv"), 3, "does not exist"},
      {"evaluate " + path("missing.csv") + " " + path("missing_too.csv"), 2, "cannot open"},
      {"evaluate onlyone.csv", 1, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.arguments);
    const RunResult result = run_vcm(c.arguments);
    EXPECT_EQ(result.exit_code, c.exit_code) << result.output;
    EXPECT_NE(result.output.find(c.message), std::string::npos) << result.output;
  }
  EXPECT_FALSE(fs::exists(path("a.csv")));
}

TEST_F(SampleEvaluateCommand, SampleEstimateEvaluateRoundTrip) {
  RunResult result = run_vcm("sample sphere -n 3000 -o " + path("gt.ply") + " --seed 4");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_vcm("estimate " + path("gt.ply") + " -o " + path("estimate.ply") + " -r 0.15 -R 0.5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_vcm("evaluate " + path("estimate.ply") + " " + path("gt.ply") + " --json " + path("report.json"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("normal angle (deg)"), std::string::npos) << result.output;
  std::ifstream json(path("report.json"));
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  const std::string key = "\"normal_angle_degrees\": {\"count\": 3000, \"mean\": ";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_LT(std::stod(text.substr(at + key.size())), 2.0);  // a dense sphere: normals within 2°

  // The same cloud in another order is refused.
  result = run_vcm("sample sphere -n 3000 -o " + path("other.ply") + " --seed 5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_vcm("evaluate " + path("estimate.ply") + " " + path("other.ply"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("not the same cloud"), std::string::npos) << result.output;
}

}  // namespace
