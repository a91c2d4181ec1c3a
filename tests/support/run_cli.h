// tests/support/run_cli.h — runs the built `vcm` program (VCM_CLI_PATH, set by tests/CMakeLists.txt)
// through the shell and returns its exit code with stdout and stderr together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace vcm::testing {

struct RunResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

/// `vcm ARGUMENTS 2>&1`; a shell prefix (e.g. "ulimit -v 1000000;") may precede the program.
inline RunResult run_vcm(const std::string& arguments, const std::string& shell_prefix = "") {
  const std::string command = shell_prefix + std::string(VCM_CLI_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

}  // namespace vcm::testing
