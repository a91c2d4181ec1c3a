// tests/cli/estimate_any_dimension_test.cpp — `vcm estimate --dimension D --method ...`: field
// names, closed-form answers through the CLI (circle curvature, hypersphere normals), the same
// output for any thread count with a given seed, and exit codes.
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using vcm::testing::run_vcm;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  }
};

Table read_csv(const fs::path& path) {
  std::ifstream file(path);
  Table table;
  std::string line, field;
  std::getline(file, line);
  std::stringstream names(line);
  while (std::getline(names, field, ',')) table.header.push_back(field);
  while (std::getline(file, line)) {
    std::stringstream values(line);
    std::vector<double> row;
    while (std::getline(values, field, ',')) row.push_back(std::stod(field));
    table.rows.push_back(row);
  }
  return table;
}

std::string slurp(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

class EstimateAnyDimension : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("vcm_any_dimension_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

TEST_F(EstimateAnyDimension, PlanarCircleGivesItsCurvatureAndRadialNormals) {
  const double rho = 1.5;
  std::mt19937 random(12);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  {
    std::ofstream file(folder_ / "circle.xyz");  // x y z, z ignored with --dimension 2
    for (int i = 0; i < 3000; ++i) {
      const double t = angle(random);
      file << rho * std::cos(t) << ' ' << rho * std::sin(t) << " 7.0\n";
    }
  }
  const auto result = run_vcm("estimate " + (folder_ / "circle.xyz").string() + " -o " + (folder_ / "out.csv").string() +
                              " --dimension 2 -R 0.6 -r 0.3");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const Table table = read_csv(folder_ / "out.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"x", "y", "nx", "ny", "l1", "l2", "k", "edge_score", "corner"}));
  ASSERT_EQ(table.rows.size(), 3000u);
  double mean = 0.0, worst_angle = 0.0;
  for (const auto& row : table.rows) {
    mean += row[6] * rho / 3000.0;
    const double radial = (row[0] * row[2] + row[1] * row[3]) / std::hypot(row[0], row[1]);
    worst_angle = std::max(worst_angle, std::acos(std::min(1.0, radial)) * 180.0 / std::numbers::pi);
    EXPECT_EQ(row[8], 0.0);
  }
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_LT(worst_angle, 0.5);
}

TEST_F(EstimateAnyDimension, FourDimensionalCsvGivesRadialNormals) {
  std::mt19937 random(4);
  std::normal_distribution<double> normal;
  {
    std::ofstream file(folder_ / "s3.csv");
    file << "x0,x1,x2,x3\n";
    for (int i = 0; i < 2000; ++i) {
      double v[4], norm = 0.0;
      for (double& x : v) norm += (x = normal(random)) * x;
      norm = std::sqrt(norm);
      file << v[0] / norm << ',' << v[1] / norm << ',' << v[2] / norm << ',' << v[3] / norm << '\n';
    }
  }
  const auto result = run_vcm("estimate " + (folder_ / "s3.csv").string() + " -o " + (folder_ / "out.csv").string() +
                              " --dimension 4 --method monte-carlo --samples 64 -R 0.5 -r 0.9 --kernel hat");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const Table table = read_csv(folder_ / "out.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"x0", "x1", "x2", "x3", "n0", "n1", "n2", "n3", "l1", "l2", "l3", "l4",
                                                    "edge_score"}));
  double worst = 0.0;
  for (const auto& row : table.rows) {
    double dot = 0.0;
    for (int k = 0; k < 4; ++k) dot += row[static_cast<std::size_t>(k)] * row[static_cast<std::size_t>(4 + k)];
    worst = std::max(worst, std::acos(std::min(1.0, dot)) * 180.0 / std::numbers::pi);  // oriented outwards
    EXPECT_GE(row[8], row[9]);
  }
  EXPECT_LT(worst, 3.0);  // 2000 points: coarser than the library test's 4000 (1°)
}

TEST_F(EstimateAnyDimension, MonteCarloIn3DIsTheSameForAnyThreadCount) {
  std::mt19937 random(9);
  std::normal_distribution<double> normal;
  {
    std::ofstream file(folder_ / "sphere.xyz");
    for (int i = 0; i < 1000; ++i) {
      const double x = normal(random), y = normal(random), z = normal(random), n = std::sqrt(x * x + y * y + z * z);
      file << x / n << ' ' << y / n << ' ' << z / n << '\n';
    }
  }
  for (const std::string method : {"monte-carlo", "monte-carlo-paper"}) {
    SCOPED_TRACE(method);
    const std::string common = "estimate " + (folder_ / "sphere.xyz").string() + " -R 0.4 -r 0.35 --seed 5 --method " + method +
                               (method == "monte-carlo" ? " --samples 32" : " --samples 150000");
    const auto one = run_vcm(common + " -o " + (folder_ / "one.csv").string() + " --threads 1");
    const auto two = run_vcm(common + " -o " + (folder_ / "two.csv").string() + " --threads 2");
    ASSERT_EQ(one.exit_code, 0) << one.output;
    ASSERT_EQ(two.exit_code, 0) << two.output;
    EXPECT_EQ(slurp(folder_ / "one.csv"), slurp(folder_ / "two.csv"));
    const Table table = read_csv(folder_ / "one.csv");
    ASSERT_EQ(table.header.size(), 25u);
    EXPECT_EQ(table.header[3], "nx");
    EXPECT_EQ(table.header[24], "boundary");
    double worst = 0.0;
    for (const auto& row : table.rows) worst = std::max(worst, std::acos(std::min(1.0, row[0] * row[3] + row[1] * row[4] + row[2] * row[5])));
    EXPECT_LT(worst * 180.0 / std::numbers::pi, 5.0);
  }
}

TEST_F(EstimateAnyDimension, ExitCodes) {
  {
    std::ofstream file(folder_ / "bad.csv");
    file << "x0,x1,x2\n1,2,3\n4,5,6\n7,8,9\n1,1,1\n";
  }
  const std::string out = " -o " + (folder_ / "out.csv").string();
  EXPECT_EQ(run_vcm("estimate " + (folder_ / "bad.csv").string() + out + " --dimension 4 --method monte-carlo").exit_code, 2);
  EXPECT_EQ(run_vcm("estimate " + (folder_ / "bad.csv").string() + out + " --dimension 5").exit_code, 1);  // exact in 5D
  EXPECT_EQ(run_vcm("estimate " + (folder_ / "bad.csv").string() + out + " --method nonsense").exit_code, 1);
  EXPECT_EQ(run_vcm("estimate " + (folder_ / "bad.csv").string() + " -o " + (folder_ / "no/out.csv").string() +
                    " --dimension 2").exit_code, 3);
  EXPECT_FALSE(fs::exists(folder_ / "out.csv"));
}

}  // namespace
