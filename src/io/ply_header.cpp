// src/io/ply_header.cpp — PLY header syntax: "ply", "format ...", "element NAME COUNT",
// "property TYPE NAME", "property list LENGTH_TYPE ITEM_TYPE NAME", "comment", "obj_info",
// "end_header" (Greg Turk's PLY format).
#include "io/ply_header.h"

#include "io/read_support.h"

#include <array>
#include <charconv>
#include <optional>

namespace vcm::detail {

std::size_t size_of(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 8;
}

namespace {

struct TypeName {
  std::string_view name;
  ScalarType type;
};
constexpr std::array<TypeName, 16> type_names{{
    {"char", ScalarType::Int8},
    {"int8", ScalarType::Int8},
    {"uchar", ScalarType::UInt8},
    {"uint8", ScalarType::UInt8},
    {"short", ScalarType::Int16},
    {"int16", ScalarType::Int16},
    {"ushort", ScalarType::UInt16},
    {"uint16", ScalarType::UInt16},
    {"int", ScalarType::Int32},
    {"int32", ScalarType::Int32},
    {"uint", ScalarType::UInt32},
    {"uint32", ScalarType::UInt32},
    {"float", ScalarType::Float32},
    {"float32", ScalarType::Float32},
    {"double", ScalarType::Float64},
    {"float64", ScalarType::Float64},
}};

std::optional<ScalarType> parse_type(std::string_view name) {
  for (const TypeName& entry : type_names) {
    if (entry.name == name) return entry.type;
  }
  return std::nullopt;
}

PlyProperty parse_property(const std::string& file, std::size_t line, std::string_view rest) {
  PlyProperty property;
  std::string_view token;
  if (!next_token(rest, token)) throw_input_error(file, line, "property has no type");
  if (token == "list") {
    property.is_list = true;
    std::string_view length_name;
    if (!next_token(rest, length_name) || !next_token(rest, token)) {
      throw_input_error(file, line, "list property needs a length type and an item type");
    }
    const auto length_type = parse_type(length_name);
    if (!length_type)
      throw_input_error(file, line, "unknown property type " + quote_token(length_name));
    property.length_type = *length_type;
  }
  const auto type = parse_type(token);
  if (!type) throw_input_error(file, line, "unknown property type " + quote_token(token));
  property.type = *type;
  std::string_view name;
  if (!next_token(rest, name)) throw_input_error(file, line, "property has no name");
  if (next_token(rest, token)) throw_input_error(file, line, "unexpected " + quote_token(token));
  property.name = std::string(name);
  return property;
}

void parse_format(const std::string& file, std::size_t line, std::string_view rest,
                  PlyHeader& header) {
  std::string_view name;
  if (!next_token(rest, name)) throw_input_error(file, line, "format line names no format");
  if (name == "ascii") {
    header.format = PlyFormat::Ascii;
  } else if (name == "binary_little_endian") {
    header.format = PlyFormat::BinaryLittleEndian;
  } else if (name == "binary_big_endian") {
    header.format = PlyFormat::BinaryBigEndian;
  } else {
    throw_input_error(file, line,
                      "unknown format " + quote_token(name) +
                          " (expected ascii, binary_little_endian or binary_big_endian)");
  }
}

}  // namespace

PlyHeader parse_ply_header(const std::string& file, std::string_view bytes) {
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.next(line) || trim_blanks(line) != "ply") {
    throw_input_error(file, 1, "not a PLY file (the first line must be 'ply')");
  }
  PlyHeader header;
  bool has_format = false;
  while (lines.next(line)) {
    const std::size_t number = lines.line_number();
    std::string_view rest = line;
    std::string_view keyword;
    if (!next_token(rest, keyword) || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      parse_format(file, number, rest, header);
      has_format = true;
    } else if (keyword == "element") {
      std::string_view name;
      std::string_view count;
      std::string_view extra;
      if (!next_token(rest, name) || !next_token(rest, count) || next_token(rest, extra)) {
        throw_input_error(file, number, "expected 'element NAME COUNT'");
      }
      PlyElement element;
      element.name = std::string(name);
      element.header_line = number;
      const auto [end, error] =
          std::from_chars(count.data(), count.data() + count.size(), element.count);
      if (error != std::errc() || end != count.data() + count.size()) {
        throw_input_error(file, number, "invalid element count " + quote_token(count));
      }
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) throw_input_error(file, number, "property before any element");
      PlyElement& element = header.elements.back();
      PlyProperty property = parse_property(file, number, rest);
      for (const PlyProperty& other : element.properties) {
        if (other.name == property.name) {
          throw_input_error(file, number, "duplicate property " + quote_token(property.name));
        }
      }
      element.properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      if (!has_format) throw_input_error(file, number, "header has no format line");
      header.body_offset = lines.offset();
      header.body_first_line = number + 1;
      return header;
    } else {
      throw_input_error(file, number, "unknown header keyword " + quote_token(keyword));
    }
  }
  throw_input_error(file, 0, "header has no end_header line");
}

}  // namespace vcm::detail
