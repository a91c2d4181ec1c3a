// include/vcm/io/read_point_chunks.h — the x y z of a point cloud file, a chunk of rows at a time,
// for clouds larger than memory (the out-of-core run, include/vcm/pipeline/estimate_file.h).
//
// In: a path (the formats and messages of read_point_cloud.h) and a chunk size. Out: the rows'
// positions in file order, handed to a callback chunk by chunk; the extras are not read.
// ASCII PLY, binary PLY (vertices of fixed size: no list property in or before the vertex
// element), LAS, XYZ/TXT, CSV and PCD with DATA binary are streamed: the file is mapped and the
// pages already parsed are handed back, so the resident memory stays about one chunk whatever
// the file's size. Binary PLY with lists before or in the vertices, PCD with DATA ascii or
// binary_compressed, and OFF are read whole first (read_point_cloud), then handed out in chunks.
//
//   vcm::read_point_chunks("scan.las", 1 << 20, [&](const vcm::Points& chunk) { ... });
#pragma once

#include "vcm/types.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace vcm {

/// Called with each chunk: #rows by 3, 1 <= #rows <= chunk_rows, in file order.
using PointChunkConsumer = std::function<void(const Points& chunk)>;

/// Reads a point cloud's positions in chunks.
///
/// @param[in] path        as for read_point_cloud()
/// @param[in] chunk_rows  the most rows per chunk, >= 1
/// @param[in] consume     called once per chunk, in file order; what it throws goes through
/// @return the number of points, >= 4
/// @throws vcm::InputError with read_point_cloud()'s message for the first problem in the file,
///         possibly after some chunks were handed out ("cloud.xyz:1234567: non-numeric token
///         'abc'", "cloud.xyz: 3 points, at least 4 are needed")
/// @throws std::invalid_argument for chunk_rows 0
std::uint64_t read_point_chunks(const std::string& path, std::size_t chunk_rows, const PointChunkConsumer& consume);

/// For a format that read_point_chunks() streams (ASCII PLY, binary PLY with fixed-size vertices,
/// LAS, XYZ/TXT, CSV, binary PCD), a bound on its point count read cheaply: the header's count
/// (PLY, LAS, PCD), the number of lines (XYZ, CSV: one pass over the file, no parsing). Empty for
/// the formats it reads whole (binary PLY with lists, ASCII or compressed PCD, OFF).
/// @throws vcm::InputError as read_point_cloud() does for the path and the header
[[nodiscard]] std::optional<std::uint64_t> streamed_point_count(const std::string& path);

}  // namespace vcm
