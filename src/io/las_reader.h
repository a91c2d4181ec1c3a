// src/io/las_reader.h — internal: the LAS part of read_point_cloud() (not installed).
//
// In: the bytes of an uncompressed LAS file (ASPRS LAS 1.0 to 1.4, Point Data Record Formats 0 to
// 10). Out: the x y z of every point record, as record value × scale + offset in double
// precision; the other point attributes (intensity, classification, GPS time, colours, extra
// bytes) are not read, so the cloud has no extras. VLRs and EVLRs are skipped: the points start
// at the header's "Offset to Point Data", one "Point Data Record Length" apart. LAZ (compressed
// LAS) is refused with a message that says how to decompress it.
#pragma once

#include "io/read_support.h"

#include <string>
#include <string_view>

namespace vcm::detail {

/// Reads a LAS file.
/// @param[in] file   the path, for messages
/// @param[in] bytes  the whole file
/// @return positions #P by 3, no extras, rows in file order, #P >= 4
/// @throws InputError "file: what" for a header that is cut, forged or of another format (LAZ
///         included), a point count beyond what the file holds, or a coordinate that is not finite
[[nodiscard]] PointCloud read_las(const std::string& file, std::string_view bytes);

/// Throws the InputError for LAZ data: "dir/scan.laz: LAZ is compressed LAS, which vcm does not
/// read: decompress it first, e.g. laszip -i scan.laz -o scan.las or pdal translate scan.laz
/// scan.las" (a .las input's example output is scan_decompressed.las).
/// @param[in] file  the path, for the message; its name, for the example commands
/// @param[in] why   what shows it is LAZ, placed after the path ("" for the .laz extension)
[[noreturn]] void throw_laz_error(const std::string& file, const std::string& why);

}  // namespace vcm::detail
