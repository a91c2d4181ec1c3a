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

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace vcm::detail {

/// What the Public Header Block says, checked against the file.
struct LasHeader {
  unsigned version_minor = 0;
  std::size_t header_size = 0;        //!< "Header Size"
  std::size_t point_data_offset = 0;  //!< "Offset to Point Data"
  unsigned point_format = 0;          //!< 0 to 10
  std::size_t record_length = 0;      //!< "Point Data Record Length", >= the format's base size
  std::uint64_t point_count = 0;      //!< the points to read, <= what the file holds
  std::array<double, 3> scale{};      //!< finite, non-zero
  std::array<double, 3> offset{};     //!< finite

  /// x y z of point record `point` (< point_count) in the file's bytes (not checked finite).
  [[nodiscard]] std::array<double, 3> position(std::string_view bytes, std::uint64_t point) const;
};

/// The header of a LAS file, checked against the file's size.
/// @throws InputError as read_las() does for the header
[[nodiscard]] LasHeader read_las_header(const std::string& file, std::string_view bytes);

/// "point 5 of 1000: ", the prefix of a message about one point record.
[[nodiscard]] std::string las_point_text(std::uint64_t point, std::uint64_t count);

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
