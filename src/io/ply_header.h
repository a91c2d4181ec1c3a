// src/io/ply_header.h — internal: the header of a PLY file, parsed (not installed).
//
// In: a file's bytes, starting with "ply". Out: its format, its elements with their counts and
// properties, and where the body starts. Counts are as claimed; nothing is allocated from them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// The encoding named by the "format" line.
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };
/// The PLY scalar types; each has two names (char = int8, ..., double = float64).
enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// One "property" line.
struct PlyProperty {
  std::string name;
  bool is_list = false;
  ScalarType type = ScalarType::Float32;       //!< value type (item type for a list)
  ScalarType length_type = ScalarType::UInt8;  //!< type of a list's length, lists only
};

/// One "element" line and the properties that follow it.
struct PlyElement {
  std::string name;                     //!< "vertex", "face", ...
  std::uint64_t count = 0;              //!< as claimed by the header, not checked yet
  std::vector<PlyProperty> properties;  //!< in header order = order in each body item
  std::size_t header_line = 0;          //!< line number of the "element" line
};

/// The whole header.
struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;      //!< first byte after the end_header line
  std::size_t body_first_line = 0;  //!< line number of the first body line (ASCII messages)
};

/// Bytes of one binary value of the type: 1, 2, 4 or 8.
[[nodiscard]] std::size_t size_of(ScalarType type);

/// Parses the header, up to and including its "end_header" line.
/// @param[in] file   the path, for messages
/// @param[in] bytes  the whole file
/// @throws InputError "file:line: what" for a line that is not valid PLY header syntax, an
///         unknown type ("cloud.ply:3: unknown property type 'float128'"), a count that is not a
///         64-bit unsigned number; "file: header has no end_header line"
[[nodiscard]] PlyHeader parse_ply_header(const std::string& file, std::string_view bytes);

}  // namespace vcm::detail
