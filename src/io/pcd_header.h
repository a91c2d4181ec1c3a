// src/io/pcd_header.h — internal: the header of a PCD file, up to its DATA line (not installed).
//
// In: the bytes of a PCD file: header lines VERSION, FIELDS (or the older COLUMNS), SIZE, TYPE,
// COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA, in any order and any case, '#' comments, blank
// lines. Out: the fields with their TYPE, SIZE and COUNT, the number of points, the DATA
// encoding and the offset of the data. COUNT defaults to 1, HEIGHT to 1, POINTS to WIDTH x
// HEIGHT; VERSION is not checked; VIEWPOINT must hold 7 numbers and is not applied.
#pragma once

#include "io/read_support.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// The DATA line's encoding.
enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// One FIELDS entry with its SIZE, TYPE and COUNT.
struct PcdField {
  std::string name;
  char type = 'F';          //!< 'I' signed integer, 'U' unsigned integer, 'F' floating point
  std::size_t size = 4;     //!< bytes per value: I/U 1, 2, 4, 8; F 4, 8
  std::uint64_t count = 1;  //!< values per point
};

/// What the header says, checked.
struct PcdHeader {
  std::vector<PcdField> fields;  //!< FIELDS order, "_" padding fields included
  std::uint64_t points = 0;     //!< POINTS = WIDTH × HEIGHT
  PcdEncoding encoding = PcdEncoding::Ascii;  //!< DATA ascii, binary or binary_compressed
  std::size_t data_offset = 0;  //!< first byte after the DATA line
  std::size_t data_line = 0;    //!< line number of the DATA line
  std::size_t fields_line = 0;  //!< line number of the FIELDS line, for messages
};

/// Reads the header up to the DATA line and checks that its parts agree: SIZE, TYPE and COUNT
/// have one entry per field, TYPE is I, U or F with a SIZE it takes (I/U 1, 2, 4, 8; F 4, 8),
/// COUNT >= 1, the values of a point are no more than the file has bytes, WIDTH x HEIGHT does not
/// overflow and equals POINTS.
/// @param[in] file   the path, for messages
/// @param[in] bytes  the whole file
/// @throws InputError "file:line: what" for the first problem ("file: no points" when empty)
[[nodiscard]] PcdHeader parse_pcd_header(const std::string& file, std::string_view bytes);

}  // namespace vcm::detail
