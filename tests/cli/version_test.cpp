// tests/cli/version_test.cpp — `vcm --version` and vcm::version(): the CMake project's version,
// then the build (SIMD width, MPI, libraries), exit code 0.
#include "vcm/version.h"

#include <gtest/gtest.h>

#include "support/run_cli.h"

#include <string>

namespace {

TEST(Version, IsTheProjectVersion) {
  EXPECT_EQ(vcm::version(), VCM_PROJECT_VERSION);
  EXPECT_EQ(vcm::build_description().rfind("vcm " VCM_PROJECT_VERSION "\n", 0), 0u);
}

TEST(Version, TheProgramPrintsTheVersionAndTheBuild) {
  const auto [exit_code, output] = vcm::testing::run_vcm("--version");
  EXPECT_EQ(exit_code, 0);
  EXPECT_EQ(output.rfind("vcm " VCM_PROJECT_VERSION "\n", 0), 0u) << output;
  for (const char* part : {"SIMD kernels: ", "MPI: ", "CGAL ", "GPL-3.0-or-later"})
    EXPECT_NE(output.find(part), std::string::npos) << part << " missing from:\n" << output;
}

}  // namespace
