// tests/sample/implicit_sample_cli_test.cpp — `vcm sample` with the implicit shapes and
// --noise-model (docs/ground_truth.md): the documented columns, normalisation to the unit ball,
// and usage errors (exit 1).
#include "support/run_cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using vcm::testing::RunResult;
using vcm::testing::run_vcm;

class ImplicitSampleCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm_implicit_sample_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  fs::path folder_;
};

/// The rows of a CSV file after its header, as numbers.
std::vector<std::vector<double>> csv_rows(const std::string& path, std::string& header) {
  std::ifstream file(path);
  std::getline(file, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(file, line);) {
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    rows.push_back(values);
  }
  return rows;
}

TEST_F(ImplicitSampleCommand, EveryImplicitShapeIsNormalisedToTheUnitBall) {
  for (const char* shape :
       {"ellipsoid", "tanglecube", "implicit-torus", "open-cylinder", "saddle", "paraboloid", "cassini"}) {
    SCOPED_TRACE(shape);
    const RunResult result = run_vcm(std::string("sample ") + shape + " -n 300 -o " + path("gt.csv"));
    ASSERT_EQ(result.exit_code, 0) << result.output;
    std::string header;
    const std::vector<std::vector<double>> rows = csv_rows(path("gt.csv"), header);
    ASSERT_EQ(rows.size(), 300u);
    EXPECT_EQ(header.substr(0, 20), "x,y,z,true_nx,true_n");
    double farthest = 0, mean[3] = {0, 0, 0};
    for (const std::vector<double>& row : rows) {
      ASSERT_EQ(row.size(), 20u);
      farthest = std::max(farthest, std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]));
      for (int k = 0; k < 3; ++k) mean[k] += row[k] / 300;
      EXPECT_TRUE(std::isinf(row[14]));  // no sharp edge
    }
    EXPECT_NEAR(farthest, 1.0, 1e-6);  // CSV keeps enough digits for this
    for (const double m : mean) EXPECT_NEAR(m, 0.0, 1e-6);
  }
}

TEST_F(ImplicitSampleCommand, NoiseModelOption) {
  RunResult result =
      run_vcm("sample tanglecube -n 2000 --noise 0.01 --noise-model gaussian -o " + path("gaussian.csv"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("gaussian"), std::string::npos) << result.output;
  result = run_vcm("sample cube -n 100 --noise 0.01 --noise-model ball -o " + path("ball.csv"));
  EXPECT_EQ(result.exit_code, 0) << result.output;
  result = run_vcm("sample cube -n 100 --noise 0.01 --noise-model cauchy -o " + path("bad.csv"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  result = run_vcm("sample saddle -n 100 --diagonal-band -o " + path("band.csv"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
}

}  // namespace
