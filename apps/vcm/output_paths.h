// apps/vcm/output_paths.h — checks every subcommand runs on its output paths before computing,
// so an hour of work never ends in "cannot write" (exit codes in conventions.md).
#pragma once

#include "vcm/errors.h"

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace vcm::cli {

/// ".PLY" → ".ply"; "" when the path has no extension.
inline std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

/// The folder of `output` must exist and be writable (OutputError, exit 3, otherwise).
inline void check_output_folder(const std::string& output) {
  std::filesystem::path folder = std::filesystem::path(output).parent_path();
  if (folder.empty()) folder = ".";
  if (!std::filesystem::is_directory(folder))
    throw OutputError(output + ": cannot write (folder '" + folder.string() + "' does not exist)");
  if (access(folder.c_str(), W_OK) != 0)
    throw OutputError(output + ": cannot write (folder '" + folder.string() + "' is not writable)");
}

/// A point-cloud output: .ply, .csv, .pcd or .las (std::invalid_argument naming `option`, exit 1,
/// otherwise) in a writable folder.
inline void check_cloud_output_path(const std::string& option, const std::string& output) {
  const std::string extension = lower_extension(output);
  if (extension != ".ply" && extension != ".csv" && extension != ".pcd" && extension != ".las")
    throw std::invalid_argument(option + ": '" + output + "' must end in .ply, .csv, .pcd or .las");
  check_output_folder(output);
}

}  // namespace vcm::cli
