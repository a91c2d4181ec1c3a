// tests/cli/segment_command_test.cpp — the `vcm segment` contract (conventions.md, §8): the
// estimate fields unchanged plus geodesic_distance and label, K and τ on stdout, the diagram
// file, and the exit codes.
#include "support/run_cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <set>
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

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

class SegmentCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = fs::temp_directory_path() / ("vcm_segment_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    const RunResult sampled = run_vcm("sample cube -n 12000 --seed 1 -o " + path("cube.ply"));
    ASSERT_EQ(sampled.exit_code, 0) << sampled.output;
  }
  static void TearDownTestSuite() { fs::remove_all(folder_); }
  static std::string path(const std::string& name) { return (folder_ / name).string(); }
  static inline fs::path folder_;
};

constexpr const char* kRadii = " -R 0.5 -r 0.15";

TEST_F(SegmentCommand, EstimateFieldsPlusDistanceAndLabel) {
  RunResult result = run_vcm("segment " + path("cube.ply") + " -o " + path("seg.csv") + kRadii + " --diagram " + path("diagram.csv"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("segments K = 6, persistence threshold tau = "), std::string::npos) << result.output;
  result = run_vcm("estimate " + path("cube.ply") + " -o " + path("estimate.csv") + kRadii);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<std::string> segmented = lines_of(path("seg.csv")), estimated = lines_of(path("estimate.csv"));
  ASSERT_EQ(segmented.size(), 12001u);
  ASSERT_EQ(estimated.size(), 12001u);
  EXPECT_EQ(segmented[0], estimated[0] + ",geodesic_distance,label");
  std::set<int> labels;
  for (std::size_t row = 1; row < segmented.size(); ++row) {
    // every estimate field is the same text: the same pipeline ran
    ASSERT_EQ(segmented[row].rfind(estimated[row] + ",", 0), 0u) << "row " << row;
    const std::vector<std::string> fields = split(segmented[row]);
    const int label = std::stoi(fields.back());
    labels.insert(label);
    const double distance = std::stod(fields[fields.size() - 2]);
    const std::vector<std::string> header = split(segmented[0]);
    const auto column = [&](const char* name) {
      return std::stoi(fields[std::find(header.begin(), header.end(), name) - header.begin()]);
    };
    // g = 0 exactly on the feature points (edge or corner) and only there
    EXPECT_EQ(distance == 0.0, column("edge") == 1 || column("corner") == 1) << "row " << row;
  }
  EXPECT_EQ(labels, (std::set<int>{0, 1, 2, 3, 4, 5}));
  const std::vector<std::string> diagram = lines_of(path("diagram.csv"));
  ASSERT_GE(diagram.size(), 7u);
  EXPECT_EQ(diagram[0], "peak,x,y,z,birth,death,prominence,label");
  EXPECT_EQ(split(diagram[1])[5], "-inf") << "the oldest peak never dies";
}

// --diagram-plot: a PNG whose signature and IHDR say 520 × 520 RGB, whose chunks' CRCs check.
TEST_F(SegmentCommand, DiagramPlotIsAPng) {
  const RunResult result = run_vcm("segment " + path("cube.ply") + " -o " + path("p.csv") + kRadii + " --diagram-plot " + path("d.png"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream file(path("d.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto u32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(u32(16), 520u);
  EXPECT_EQ(u32(20), 520u);
  // every chunk's CRC-32 (bitwise, independent of the writer's table-free loop order)
  std::size_t at = 8;
  std::vector<std::string> types;
  while (at + 12 <= bytes.size()) {
    const std::uint32_t length = u32(at);
    std::uint32_t crc = 0xffffffffu;
    for (std::size_t i = at + 4; i < at + 8 + length; ++i) {
      crc ^= std::uint8_t(bytes[i]);
      for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    EXPECT_EQ(~crc, u32(at + 8 + length)) << bytes.substr(at + 4, 4);
    types.push_back(bytes.substr(at + 4, 4));
    at += 12 + length;
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  EXPECT_EQ(at, bytes.size());
  EXPECT_EQ(run_vcm("segment " + path("cube.ply") + " -o " + path("p.csv") + " --diagram-plot " + path("d.jpg")).exit_code, 1);
}

TEST_F(SegmentCommand, GivenThresholdAndGraphOptions) {
  // τ above every finite prominence: one segment for the connected cube.
  RunResult result = run_vcm("segment " + path("cube.ply") + " -o " + path("one.ply") + kRadii + " --persistence 100");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("segments K = 1, persistence threshold tau = 100 (given)"), std::string::npos) << result.output;
  // The default cap is printed; "inf" clusters the plain g (§8 as written): both give the 6 faces.
  result = run_vcm("segment " + path("cube.ply") + " -o " + path("capped.csv") + kRadii);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("sigma = 0.75 (derived: 5 r)"), std::string::npos) << result.output;
  result = run_vcm("segment " + path("cube.ply") + " -o " + path("plain.csv") + kRadii + " --distance-cap inf");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("sigma = inf\n"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("segments K = 6,"), std::string::npos) << result.output;
  result = run_vcm("segment " + path("cube.ply") + " -o " + path("knn.csv") + kRadii + " --knn-graph 10");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("segments K = 6,"), std::string::npos) << result.output;
  result = run_vcm("segment " + path("cube.ply") + " -o " + path("small.csv") + kRadii + " --min-size 100000");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("segments K = 1,"), std::string::npos) << "every segment is too small: " << result.output;
}

TEST_F(SegmentCommand, ExitCodes) {
  const std::string input = path("cube.ply");
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --persistence -1").exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --rips-radius 0").exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --distance-cap 0").exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --distance-cap nan").exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --rips-radius 0.1 --knn-graph 5").exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --diagram " + path("d.txt")).exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.txt")).exit_code, 1);
  EXPECT_EQ(run_vcm("segment " + path("missing.ply") + " -o " + path("x.csv")).exit_code, 2);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("no/such/folder/x.csv")).exit_code, 3);
  EXPECT_EQ(run_vcm("segment " + input + " -o " + path("x.csv") + " --diagram " + path("no/such/d.csv")).exit_code, 3);
  EXPECT_FALSE(fs::exists(path("x.csv"))) << "no partial output";
}

}  // namespace
