// src/io/ply_reader.h — internal: the PLY part of read_point_cloud() (not installed).
//
// In: the bytes of a PLY file (ascii, binary_little_endian or binary_big_endian). Out: the scalar
// properties of its "vertex" element: x y z as positions, the others as extras in header order;
// list properties and every other element (faces, edges, ...) are skipped.
#pragma once

#include "io/read_support.h"

#include "io/ply_header.h"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace vcm::detail {

/// Reads the vertex element of a PLY file.
/// @param[in] file   the path, for messages
/// @param[in] bytes  the whole file
/// @return positions #P by 3 and one extra per other scalar vertex property, #P >= 4
/// @throws InputError naming the file and, for header and ASCII-body problems, the line
[[nodiscard]] PointCloud read_ply(const std::string& file, std::string_view bytes);

/// Where a binary PLY's vertex records lie, for a reader that decodes them a chunk at a time.
struct PlyVertexRecords {
  std::size_t first_byte = 0;  //!< of the first vertex
  std::size_t stride = 0;      //!< bytes per vertex
  std::uint64_t count = 0;     //!< vertices, all within the file
  std::array<std::size_t, 3> xyz_offset{};  //!< of x, y, z within a vertex
  std::array<ScalarType, 3> xyz_type{};
  bool swap_bytes = false;

  /// The x y z of vertex `index` (< count) in the file's bytes.
  [[nodiscard]] std::array<double, 3> position(std::string_view bytes, std::uint64_t index) const;
};

/// The vertex records of a binary PLY whose vertices have fixed size: no list property in the
/// vertex element nor in an element before it. Empty for an ASCII PLY or lists there, which
/// read_ply() reads whole.
/// @throws InputError as read_ply() does for the header, and "file: truncated binary body:
///         expected 1000 vertices, file ends after 412"
[[nodiscard]] std::optional<PlyVertexRecords> ply_vertex_records(const std::string& file, std::string_view bytes);

/// An ASCII PLY's vertex positions in file order, each with the bytes of the file read so far
/// (for a reader that hands the pages back), checked and with the messages of read_ply(), the
/// count's ("no points", "3 points, at least 4 are needed") left to the caller. False, having
/// visited nothing, for a binary PLY.
/// @throws InputError as read_ply() does
bool for_each_ascii_ply_position(const std::string& file, std::string_view bytes,
                                 const std::function<void(const std::array<double, 3>&, std::size_t)>& visit);

}  // namespace vcm::detail
