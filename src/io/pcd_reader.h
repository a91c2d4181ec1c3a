// src/io/pcd_reader.h — internal: the PCD part of read_point_cloud() (not installed).
//
// In: the bytes of a PCD file (the Point Cloud Library's format, header version 0.7: VERSION,
// FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA; '#' comments), with
// DATA ascii, binary or binary_compressed (LZF, fields stored one after the other).
// Out: x y z as positions; normal_x normal_y normal_z as the extras nx ny nz; every other field
// as an extra under its own name (a field of COUNT k > 1 as k extras name_0 ... name_{k-1});
// padding fields named "_" are skipped. Points whose x, y or z is NaN (the invalid points of an
// organized PCL cloud) are skipped, and a line on stderr says how many.
#pragma once

#include "io/read_support.h"

#include <string>
#include <string_view>

namespace vcm::detail {

/// Reads a PCD file.
/// @param[in] file   the path, for messages and the stderr line about skipped NaN points
/// @param[in] bytes  the whole file
/// @return positions #P by 3 and the extras, rows in file order without the NaN points, #P >= 4
/// @throws InputError naming the file and, for the header and ASCII data, the line
[[nodiscard]] PointCloud read_pcd(const std::string& file, std::string_view bytes);

}  // namespace vcm::detail
