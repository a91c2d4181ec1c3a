// fuzz/fuzz_read_file.h — the body shared by the fuzz targets: the input bytes become a file with
// the format's extension, and vcm::read_point_cloud reads it.
//
// A vcm::InputError is the documented answer to a bad file and ends the run quietly. Anything
// else — another exception (std::bad_alloc from a count taken on trust, std::length_error), a
// crash, an ASan or UBSan report, a run past -timeout — is a finding.
#pragma once

#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace vcm::fuzz {

/// The file this process fuzzes through: one per process (parallel jobs do not collide), in
/// /dev/shm where there is one (no disk writes), removed at exit.
inline const std::string& scratch_path(const char* extension) {
  static const std::string path = [extension] {
    const std::filesystem::path folder =
        std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    return (folder / ("vcm-fuzz-" + std::to_string(::getpid()) + extension)).string();
  }();
  static const bool registered = [] {
    std::atexit([] { std::remove(path.c_str()); });
    return true;
  }();
  (void)registered;
  return path;
}

/// Writes data to the scratch file and reads it back as a point cloud.
inline int read_as_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::string& path = scratch_path(extension);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();  // the harness itself failed: say so loudly
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  if (std::fclose(file) != 0) std::abort();
  try {
    const PointCloud cloud = read_point_cloud(path);
    // What a reader returns is whole: at least 4 rows, finite positions, one extra row per point.
    if (cloud.positions.rows() < 4 || !cloud.positions.allFinite() ||
        cloud.extra_values.rows() != cloud.positions.rows() ||
        static_cast<std::size_t>(cloud.extra_values.cols()) != cloud.extra_names.size())
      std::abort();
  } catch (const InputError&) {
    // the documented rejection
  }
  return 0;
}

}  // namespace vcm::fuzz
