// fuzz/fuzz_read_file.h — the body shared by the fuzz targets: the input bytes become a file with
// the format's extension, and vcm::read_point_cloud reads it; vcm::read_point_chunks (the
// streamed reader of the out-of-core run) reads it too, in chunks of 1 to 7 rows, and must give
// the same positions bit for bit, or the same InputError message.
//
// A vcm::InputError is the documented answer to a bad file and ends the run quietly. Anything
// else — another exception (std::bad_alloc from a count taken on trust, std::length_error), a
// crash, an ASan or UBSan report, a run past -timeout — is a finding.
#pragma once

#include "vcm/errors.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/io/read_point_cloud.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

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
  std::string whole_error;
  Points whole;
  try {
    const PointCloud cloud = read_point_cloud(path);
    // What a reader returns is whole: at least 4 rows, finite positions, one extra row per point.
    if (cloud.positions.rows() < 4 || !cloud.positions.allFinite() ||
        cloud.extra_values.rows() != cloud.positions.rows() ||
        static_cast<std::size_t>(cloud.extra_values.cols()) != cloud.extra_names.size())
      std::abort();
    whole = cloud.positions;
  } catch (const InputError& error) {
    whole_error = error.what();  // the documented rejection
  }
  // The streamed reader: the same rows or the same message.
  std::vector<double> streamed;
  std::string streamed_error;
  try {
    (void)read_point_chunks(path, 1 + size % 7, [&](const Points& chunk) {
      for (Eigen::Index i = 0; i < chunk.rows(); ++i)
        for (int axis = 0; axis < 3; ++axis) streamed.push_back(chunk(i, axis));
    });
  } catch (const InputError& error) {
    streamed_error = error.what();
  }
  if (streamed_error != whole_error) std::abort();
  if (whole_error.empty() &&
      (streamed.size() != static_cast<std::size_t>(whole.size()) ||
       std::memcmp(streamed.data(), whole.data(), streamed.size() * sizeof(double)) != 0))
    std::abort();
  return 0;
}

}  // namespace vcm::fuzz
