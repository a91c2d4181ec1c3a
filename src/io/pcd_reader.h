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

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace vcm::detail {

/// Reads a PCD file.
/// @param[in] file   the path, for messages and the stderr line about skipped NaN points
/// @param[in] bytes  the whole file
/// @return positions #P by 3 and the extras, rows in file order without the NaN points, #P >= 4
/// @throws InputError naming the file and, for the header and ASCII data, the line
[[nodiscard]] PointCloud read_pcd(const std::string& file, std::string_view bytes);

/// Called with each kept point's x y z and the byte offset just past its record.
using PcdPositionConsumer = std::function<void(const std::array<double, 3>& position, std::size_t parsed)>;

/// The x y z of a PCD file whose DATA is binary, point by point in file order, as read_pcd()
/// reads them (NaN points skipped and counted on stderr; the same checks and messages), for the
/// streamed reader (read_point_chunks.h). Empty, before any point is handed out, for DATA ascii
/// and binary_compressed, which read_pcd() reads whole.
/// @return the number of points kept
/// @throws InputError as read_pcd() does
std::optional<std::uint64_t> for_each_binary_pcd_position(const std::string& file, std::string_view bytes,
                                                         const PcdPositionConsumer& add);

}  // namespace vcm::detail
