// tests/cli/estimate_any_dimension_test.cpp — `vcm estimate --dimension D --method ...`: field
// names, closed-form answers through the CLI (circle curvature, hypersphere normals), the same
// output for any thread count with a given seed, --raw-vcm with the Monte-Carlo methods (its
// columns, positive semi-definite, summing to the exact V(p)), and exit codes.
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

// 400 points on the unit sphere, for the --raw-vcm tests.
void write_unit_sphere(const fs::path& path, int count, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  std::ofstream file(path);
  file.precision(17);
  for (int i = 0; i < count; ++i) {
    const double x = normal(random), y = normal(random), z = normal(random), n = std::sqrt(x * x + y * y + z * z);
    file << x / n << ' ' << y / n << ' ' << z / n << '\n';
  }
}

const std::vector<std::string> kRawColumns = {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"};

// The six raw columns of every row: {xx, xy, xz, yy, yz, zz}.
std::vector<std::array<double, 6>> raw_vcm(const Table& table) {
  const int first = table.column("vxx");
  std::vector<std::array<double, 6>> v;
  for (const auto& row : table.rows) {
    std::array<double, 6> entries{};
    for (int k = 0; k < 6; ++k) entries[static_cast<std::size_t>(k)] = row[static_cast<std::size_t>(first + k)];
    v.push_back(entries);
  }
  return v;
}

TEST_F(EstimateAnyDimension, MonteCarloRawVcmWritesTheSixColumnsOnlyWhenAsked) {
  write_unit_sphere(folder_ / "sphere.xyz", 400, 3);
  for (const std::string method : {"monte-carlo", "monte-carlo-paper"}) {
    SCOPED_TRACE(method);
    const std::string common = "estimate " + (folder_ / "sphere.xyz").string() + " -R 0.3 -r 0.3 --method " + method +
                               (method == "monte-carlo" ? " --samples 32" : " --samples 40000");
    const auto with = run_vcm(common + " --raw-vcm -o " + (folder_ / "with.csv").string());
    const auto without = run_vcm(common + " -o " + (folder_ / "without.csv").string());
    ASSERT_EQ(with.exit_code, 0) << with.output;
    ASSERT_EQ(without.exit_code, 0) << without.output;
    const Table raw = read_csv(folder_ / "with.csv"), plain = read_csv(folder_ / "without.csv");
    // The exact path's names and order: the 25 estimate columns, then vxx .. vzz.
    ASSERT_EQ(raw.header.size(), 31u);
    EXPECT_EQ(std::vector<std::string>(raw.header.begin(), raw.header.begin() + 25), plain.header);
    EXPECT_EQ(std::vector<std::string>(raw.header.begin() + 25, raw.header.end()), kRawColumns);
    ASSERT_EQ(plain.header.size(), 25u);
    for (const std::string& name : kRawColumns) EXPECT_EQ(plain.column(name), -1) << name;
    // The raw columns are added, nothing else changes (same seed).
    ASSERT_EQ(raw.rows.size(), plain.rows.size());
    for (std::size_t i = 0; i < raw.rows.size(); ++i)
      EXPECT_EQ(std::vector<double>(raw.rows[i].begin(), raw.rows[i].begin() + 25), plain.rows[i]) << "row " << i;
  }
}

TEST_F(EstimateAnyDimension, MonteCarloRawVcmIsPositiveSemiDefiniteAndSumsToTheExactVcm) {
  const int count = 400;
  write_unit_sphere(folder_ / "sphere.xyz", count, 3);
  const std::string common = "estimate " + (folder_ / "sphere.xyz").string() + " -R 0.3 -r 0.3 --raw-vcm";
  const auto monte_carlo = run_vcm(common + " --method monte-carlo --seed 2 -o " + (folder_ / "mc.csv").string());
  const auto exact = run_vcm(common + " -o " + (folder_ / "exact.csv").string());
  ASSERT_EQ(monte_carlo.exit_code, 0) << monte_carlo.output;
  ASSERT_EQ(exact.exit_code, 0) << exact.output;
  const auto mc = raw_vcm(read_csv(folder_ / "mc.csv")), reference = raw_vcm(read_csv(folder_ / "exact.csv"));
  ASSERT_EQ(mc.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(reference.size(), mc.size());

  // The six columns are the upper triangle of a symmetric matrix; positive semi-definite: every
  // principal minor is >= 0 (to rounding, relative to the trace).
  for (std::size_t i = 0; i < mc.size(); ++i) {
    const auto [xx, xy, xz, yy, yz, zz] = mc[i];
    const double trace = xx + yy + zz, eps = 1e-9;
    ASSERT_GT(trace, 0.0) << "row " << i;
    EXPECT_GE(std::min({xx, yy, zz}), -eps * trace) << "row " << i;
    EXPECT_GE(std::min({xx * yy - xy * xy, xx * zz - xz * xz, yy * zz - yz * yz}), -eps * trace * trace) << "row " << i;
    const double det = xx * (yy * zz - yz * yz) - xy * (xy * zz - xz * yz) + xz * (xy * yz - xz * yy);
    EXPECT_GE(det, -eps * trace * trace * trace) << "row " << i;
  }

  // Summed over the cloud, the estimate is the exact sum within a few standard errors. The points'
  // estimates are independent, so the standard error of the sum of entry k is sqrt(Σ (mc − exact)²);
  // a bias would put the sum about sqrt(#points) = 20 of them away.
  std::array<double, 6> mc_sum{}, exact_sum{}, squared_error{};
  for (std::size_t i = 0; i < mc.size(); ++i)
    for (std::size_t k = 0; k < 6; ++k) {
      mc_sum[k] += mc[i][k];
      exact_sum[k] += reference[i][k];
      squared_error[k] += (mc[i][k] - reference[i][k]) * (mc[i][k] - reference[i][k]);
    }
  const double exact_trace = exact_sum[0] + exact_sum[3] + exact_sum[5];
  ASSERT_GT(exact_trace, 0.0);
  for (std::size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE(kRawColumns[k]);
    const double standard_error = std::sqrt(squared_error[k]);
    EXPECT_GT(standard_error, 0.0);                   // a Monte-Carlo estimate, not the exact V(p)
    EXPECT_LT(standard_error, 1e-3 * exact_trace);    // and a tolerance that still tells something
    EXPECT_NEAR(mc_sum[k], exact_sum[k], 5.0 * standard_error);
  }
  EXPECT_NEAR((mc_sum[0] + mc_sum[3] + mc_sum[5]) / exact_trace, 1.0, 2e-3);
}

TEST_F(EstimateAnyDimension, RawVcmOutside3DIsAUsageErrorNamingTheOption) {
  write_unit_sphere(folder_ / "sphere.xyz", 50, 3);
  {
    std::ofstream file(folder_ / "s3.csv");
    file << "x0,x1,x2,x3\n";
    for (int i = 0; i < 20; ++i) file << std::cos(i) << ',' << std::sin(i) << ',' << std::cos(2 * i) << ',' << std::sin(2 * i) << '\n';
  }
  const std::string out = " -o " + (folder_ / "out.csv").string() + " --raw-vcm";
  for (const std::string arguments : {(folder_ / "sphere.xyz").string() + " --dimension 2",
                                      (folder_ / "sphere.xyz").string() + " --dimension 2 --method monte-carlo",
                                      (folder_ / "s3.csv").string() + " --dimension 4 --method monte-carlo"}) {
    SCOPED_TRACE(arguments);
    const auto result = run_vcm("estimate " + arguments + out);
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_NE(result.output.find("--raw-vcm"), std::string::npos) << result.output;
  }
  EXPECT_FALSE(fs::exists(folder_ / "out.csv"));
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
