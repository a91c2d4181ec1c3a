// tests/render/render_command_test.cpp — the `vcm render` contract (docs/render.md,
// conventions.md): a PNG of the requested size, the same bytes on every run, each colouring,
// and the exit codes with their messages.
#include "render/inflate.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

namespace {

namespace fs = std::filesystem;

using vcm::testing::RunResult;
using vcm::testing::run_vcm;

std::vector<std::uint8_t> file_bytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

class RenderCommand : public ::testing::Test {
 protected:
  // A sphere of 2,000 points with the columns that vcm estimate and vcm segment write.
  static void SetUpTestSuite() {
    folder_ = fs::temp_directory_path() / ("vcm_render_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    std::ofstream ply(path("sphere.ply"));
    constexpr int kCount = 2000;
    ply << "ply\nformat ascii 1.0\nelement vertex " << kCount << "\n";
    for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "mean_abs_curvature", "edge", "corner"}) ply << "property double " << name << "\n";
    ply << "property int label\nend_header\n";
    const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kCount; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / kCount, ring = std::sqrt(1.0 - z * z);
      const double x = ring * std::cos(golden_angle * k), y = ring * std::sin(golden_angle * k);
      ply << x << " " << y << " " << z << " " << x << " " << y << " " << z << " " << 2.0 + x << " " << (std::abs(z) < 0.05) << " "
          << (z > 0.97) << " " << (x > 0) + 2 * (y > 0) << "\n";
    }
    std::ofstream xyz(path("plain.xyz"));
    for (int k = 0; k < 50; ++k) xyz << k % 5 << " " << k / 5 % 5 << " " << k / 25 << "\n";
  }
  static void TearDownTestSuite() { fs::remove_all(folder_); }
  static std::string path(const std::string& name) { return (folder_ / name).string(); }
  static inline fs::path folder_;
};

TEST_F(RenderCommand, WritesThePictureAndTheSameBytesTwice) {
  const std::string command = "render " + path("sphere.ply") + " --color mean_abs_curvature --width 240 --height 180 -o ";
  RunResult result = run_vcm(command + path("a.png"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("colour range ["), std::string::npos) << result.output;  // derived values on stderr
  EXPECT_NE(result.output.find("point size "), std::string::npos) << result.output;
  result = run_vcm(command + path("b.png"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<std::uint8_t> bytes = file_bytes(path("a.png"));
  EXPECT_EQ(bytes, file_bytes(path("b.png")));
  const vcm::testing::DecodedPng decoded = vcm::testing::decode_png(bytes);
  EXPECT_EQ(decoded.width, 240u);
  EXPECT_EQ(decoded.height, 180u);
}

TEST_F(RenderCommand, EveryColoringAndCamera) {
  for (const std::string options : {"--color label", "--color features", "--color edge", "--color corner", "--color z --range -1,1",
                                    "--normals hedgehog --perspective 40", "--view 0,0,1 --up 0,1,0 --zoom 1.5 --point-size 3",
                                    "--normals flat --no-legend"}) {
    SCOPED_TRACE(options);
    const RunResult result = run_vcm("render " + path("sphere.ply") + " -o " + path("c.png") + " --width 120 --height 90 " + options);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  }
  const RunResult plain = run_vcm("render " + path("plain.xyz") + " -o " + path("d.png") + " --width 64 --height 64");
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
}

TEST_F(RenderCommand, UnknownFieldNamesItAndListsTheFields) {
  const RunResult result = run_vcm("render " + path("sphere.ply") + " -o " + path("e.png") + " --color curvature");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("'curvature'"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("x y z nx ny nz mean_abs_curvature edge corner label"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(path("e.png")));
  const RunResult no_label = run_vcm("render " + path("plain.xyz") + " -o " + path("e.png") + " --color label");
  EXPECT_EQ(no_label.exit_code, 1) << no_label.output;
  EXPECT_NE(no_label.output.find("available fields: x y z"), std::string::npos) << no_label.output;
  EXPECT_EQ(run_vcm("render " + path("plain.xyz") + " -o " + path("e.png") + " --color features").exit_code, 1);
  EXPECT_EQ(run_vcm("render " + path("plain.xyz") + " -o " + path("e.png") + " --normals hedgehog").exit_code, 1);
}

TEST_F(RenderCommand, ExitCodes) {
  const std::string input = path("sphere.ply");
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.jpg")).exit_code, 1);  // not .png
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.png") + " --view 1,0").exit_code, 1);
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.png") + " --up 1,0.8,0.6").exit_code, 1);  // parallel to the view
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.png") + " --range 2,1 --color z").exit_code, 1);
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.png") + " --range 0,1").exit_code, 1);  // no scalar field
  EXPECT_EQ(run_vcm("render " + input + " -o " + path("f.png") + " --width 5").exit_code, 1);
  const RunResult missing = run_vcm("render " + path("missing.ply") + " -o " + path("f.png"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("missing.ply"), std::string::npos) << missing.output;
  const RunResult folder = run_vcm("render " + input + " -o " + path("no/such/folder/f.png"));
  EXPECT_EQ(folder.exit_code, 3) << folder.output;
  EXPECT_NE(folder.output.find("cannot write"), std::string::npos) << folder.output;
  EXPECT_FALSE(fs::exists(path("f.png")));
}

}  // namespace
