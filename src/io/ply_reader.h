// src/io/ply_reader.h — internal: the PLY part of read_point_cloud() (not installed).
//
// In: the bytes of a PLY file (ascii, binary_little_endian or binary_big_endian). Out: the scalar
// properties of its "vertex" element: x y z as positions, the others as extras in header order;
// list properties and every other element (faces, edges, ...) are skipped.
#pragma once

#include "io/read_support.h"

#include <string>
#include <string_view>

namespace vcm::detail {

/// Reads the vertex element of a PLY file.
/// @param[in] file   the path, for messages
/// @param[in] bytes  the whole file
/// @return positions #P by 3 and one extra per other scalar vertex property, #P >= 4
/// @throws InputError naming the file and, for header and ASCII-body problems, the line
[[nodiscard]] PointCloud read_ply(const std::string& file, std::string_view bytes);

}  // namespace vcm::detail
