// tests/robustness/cli_runner.h — runs the `vcm` binary (VCM_CLI_PATH) for the robustness tests:
// stdout and stderr apart, a wall-clock limit (a hang fails the test instead of stalling it) and
// an address-space limit (an allocation from an unchecked count fails instead of succeeding).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vcm::testing {

/// What one run of the binary gave.
struct CliRun {
  int exit_code = -1;  //!< the process's exit status; 124 when `timeout` killed it
  std::string out;     //!< stdout
  std::string err;     //!< stderr
};

/// Address space allowed to one run, in KiB (`ulimit -v`). The CLI needs about 100 MiB for a
/// small cloud (binary, libraries, TBB stacks); 1 GiB leaves room for that and fails every
/// allocation sized from a forged count of 5·10⁷ vertices or more (24 bytes each for x y z).
/// AddressSanitizer reserves terabytes of shadow memory up front, so under it the limit is
/// ASan's own allocation cap instead (the same 1 GiB per allocation and in resident memory).
inline constexpr long kAddressSpaceKiB = 1L << 20;

/// Quotes text for /bin/sh, single quotes included.
inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') quoted += "'\\''";
    else quoted += c;
  }
  return quoted + "'";
}

/// Runs `vcm ARGUMENTS` in a shell with `timeout` and the memory limit; stdout and stderr go to
/// files in `scratch` (a folder the caller owns and that is not the one under test).
/// `address_space_kib` replaces the limit in the plain build (ASan keeps its own).
inline CliRun run_vcm(const std::vector<std::string>& arguments, const std::filesystem::path& scratch,
                      int seconds = 120, long address_space_kib = kAddressSpaceKiB) {
  std::string command;
#if defined(__SANITIZE_ADDRESS__)
  const char* inherited = std::getenv("ASAN_OPTIONS");
  (void)address_space_kib;
  command = "ASAN_OPTIONS=" +
            shell_quote(std::string(inherited ? inherited : "") +
                        ":max_allocation_size_mb=1024:hard_rss_limit_mb=1024") +
            " ";
#else
  command = "ulimit -v " + std::to_string(address_space_kib) + " && ";
#endif
  command += "timeout " + std::to_string(seconds) + " " + shell_quote(VCM_CLI_PATH);
  for (const std::string& argument : arguments) command += " " + shell_quote(argument);
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  command += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(("sh -c " + shell_quote(command)).c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const auto slurp = [](const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
  };
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

/// The lines of text (a trailing newline ends the last one).
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

}  // namespace vcm::testing
