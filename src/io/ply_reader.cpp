// src/io/ply_reader.cpp — PLY header parsing and ASCII / binary body decoding.
//
// Format: Greg Turk's PLY ("ply", "format ...", "element NAME COUNT", "property TYPE NAME",
// "property list COUNT_TYPE ITEM_TYPE NAME", "end_header"). Elements before the vertex element
// are walked over (lists included), elements after it are not read. No count from the file is
// used to allocate before it is checked against the bytes that are actually there.
#include "io/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

namespace vcm::detail {
namespace {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };
enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  ScalarType type = ScalarType::Float32;        //!< value type (item type for a list)
  ScalarType length_type = ScalarType::UInt8;  //!< type of a list's length, lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t header_line = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;      //!< first byte after the end_header line
  std::size_t body_first_line = 0;  //!< line number of the first body line (ASCII messages)
};

struct TypeName {
  std::string_view name;
  ScalarType type;
};
constexpr std::array<TypeName, 16> type_names{{
    {"char", ScalarType::Int8},      {"int8", ScalarType::Int8},
    {"uchar", ScalarType::UInt8},    {"uint8", ScalarType::UInt8},
    {"short", ScalarType::Int16},    {"int16", ScalarType::Int16},
    {"ushort", ScalarType::UInt16},  {"uint16", ScalarType::UInt16},
    {"int", ScalarType::Int32},      {"int32", ScalarType::Int32},
    {"uint", ScalarType::UInt32},    {"uint32", ScalarType::UInt32},
    {"float", ScalarType::Float32},  {"float32", ScalarType::Float32},
    {"double", ScalarType::Float64}, {"float64", ScalarType::Float64},
}};

std::optional<ScalarType> parse_type(std::string_view name) {
  for (const TypeName& entry : type_names) {
    if (entry.name == name) return entry.type;
  }
  return std::nullopt;
}

std::size_t size_of(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Float64: return 8;
  }
  return 8;
}

template <class Scalar>
double load_scalar(const char* bytes, bool swap_bytes) {
  std::array<unsigned char, sizeof(Scalar)> raw{};
  std::memcpy(raw.data(), bytes, sizeof(Scalar));
  if (swap_bytes) std::reverse(raw.begin(), raw.end());
  Scalar value{};
  std::memcpy(&value, raw.data(), sizeof(Scalar));
  return static_cast<double>(value);
}

/// One binary value, widened to double (exact for every PLY type).
double decode(ScalarType type, const char* bytes, bool swap_bytes) {
  switch (type) {
    case ScalarType::Int8: return load_scalar<std::int8_t>(bytes, swap_bytes);
    case ScalarType::UInt8: return load_scalar<std::uint8_t>(bytes, swap_bytes);
    case ScalarType::Int16: return load_scalar<std::int16_t>(bytes, swap_bytes);
    case ScalarType::UInt16: return load_scalar<std::uint16_t>(bytes, swap_bytes);
    case ScalarType::Int32: return load_scalar<std::int32_t>(bytes, swap_bytes);
    case ScalarType::UInt32: return load_scalar<std::uint32_t>(bytes, swap_bytes);
    case ScalarType::Float32: return load_scalar<float>(bytes, swap_bytes);
    case ScalarType::Float64: return load_scalar<double>(bytes, swap_bytes);
  }
  return 0.0;
}

/// A list length must be a whole number >= 0; returns it, or nullopt.
std::optional<std::uint64_t> list_length(double value) {
  if (!(value >= 0.0) || value > 1e18 || std::floor(value) != value) return std::nullopt;
  return static_cast<std::uint64_t>(value);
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
    if (!length_type) throw_input_error(file, line, "unknown property type " + quote_token(length_name));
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

PlyHeader parse_header(const std::string& file, std::string_view bytes) {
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
      const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(),
                                                element.count);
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

/// Which table column each vertex property fills (npos for list properties, which are skipped).
ParsedTable vertex_columns(const std::string& file, const PlyElement& vertex,
                           std::vector<std::size_t>& column_of_property) {
  ParsedTable table;
  std::array<bool, 3> found{false, false, false};
  constexpr std::array<std::string_view, 3> axis_names{"x", "y", "z"};
  for (const PlyProperty& property : vertex.properties) {
    const auto axis = std::find(axis_names.begin(), axis_names.end(), property.name);
    if (property.is_list) {
      if (axis != axis_names.end()) {
        throw_input_error(file, vertex.header_line, quote_token(property.name) + " must be a scalar");
      }
      column_of_property.push_back(std::string_view::npos);
      continue;
    }
    if (axis != axis_names.end()) {
      const auto index = static_cast<std::size_t>(axis - axis_names.begin());
      table.xyz_columns[index] = table.column_names.size();
      found[index] = true;
    }
    column_of_property.push_back(table.column_names.size());
    table.column_names.push_back(property.name);
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis]) {
      throw_input_error(file, vertex.header_line,
                        "vertex element has no " + quote_token(axis_names[axis]) + " property");
    }
  }
  return table;
}

[[noreturn]] void throw_truncated(const std::string& file, const char* body_kind,
                                  const PlyElement& element, std::uint64_t complete) {
  const std::string items = element.name == "vertex" ? "vertices" : quote_token(element.name) + " elements";
  throw_input_error(file, 0,
                    std::string("truncated ") + body_kind + " body: expected " +
                        std::to_string(element.count) + " " + items + ", file ends after " +
                        std::to_string(complete));
}

/// Reads binary elements up to and including the vertex element.
void read_binary_body(const std::string& file, const PlyHeader& header, std::string_view bytes,
                      const PlyElement& vertex, const std::vector<std::size_t>& column_of_property,
                      ParsedTable& table) {
  const bool swap_bytes = (header.format == PlyFormat::BinaryBigEndian) !=
                          (std::endian::native == std::endian::big);
  const char* position = bytes.data() + header.body_offset;
  const char* const end = bytes.data() + bytes.size();
  const std::size_t column_count = table.column_names.size();
  std::vector<double> row(column_count);
  const std::array<std::size_t, 3> xyz = table.xyz_columns;

  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == &vertex;
    std::size_t minimum_stride = 0;
    bool has_lists = false;
    for (const PlyProperty& property : element.properties) {
      has_lists = has_lists || property.is_list;
      minimum_stride += size_of(property.is_list ? property.length_type : property.type);
    }
    const auto remaining = static_cast<std::size_t>(end - position);
    if (minimum_stride == 0) continue;  // an element without properties holds no bytes
    const std::uint64_t fitting = remaining / minimum_stride;
    if (!has_lists && element.count > fitting) throw_truncated(file, "binary", element, fitting);
    if (!is_vertex && !has_lists) {
      position += element.count * minimum_stride;
      continue;
    }
    if (is_vertex) table.values.reserve(std::min<std::uint64_t>(element.count, fitting) * column_count);

    for (std::uint64_t item = 0; item < element.count; ++item) {
      for (std::size_t index = 0; index < element.properties.size(); ++index) {
        const PlyProperty& property = element.properties[index];
        if (!property.is_list) {
          const std::size_t size = size_of(property.type);
          if (static_cast<std::size_t>(end - position) < size) throw_truncated(file, "binary", element, item);
          if (is_vertex) row[column_of_property[index]] = decode(property.type, position, swap_bytes);
          position += size;
          continue;
        }
        const std::size_t length_size = size_of(property.length_type);
        if (static_cast<std::size_t>(end - position) < length_size) throw_truncated(file, "binary", element, item);
        const auto length = list_length(decode(property.length_type, position, swap_bytes));
        if (!length) {
          throw_input_error(file, 0, quote_token(element.name) + " " + std::to_string(item) +
                                         ": invalid list length in " + quote_token(property.name));
        }
        position += length_size;
        const std::size_t item_size = size_of(property.type);
        if (*length > static_cast<std::size_t>(end - position) / item_size) {
          throw_truncated(file, "binary", element, item);
        }
        position += *length * item_size;
      }
      if (!is_vertex) continue;
      for (const std::size_t column : xyz) {
        if (std::isfinite(row[column])) continue;
        const std::string where =
            "vertex " + std::to_string(item + 1) + " of " + std::to_string(element.count) + ": ";
        check_coordinate(file, 0, where, row[column]);
      }
      table.values.insert(table.values.end(), row.begin(), row.end());
    }
    if (is_vertex) return;
  }
}

/// Whitespace-separated tokens across lines, keeping the line number for messages.
class TokenCursor {
 public:
  TokenCursor(std::string_view text, std::size_t first_line) : text_(text), line_(first_line) {}

  bool next(std::string_view& token) {
    while (offset_ < text_.size() && (is_blank(text_[offset_]) || text_[offset_] == '\n')) {
      if (text_[offset_] == '\n') ++line_;
      ++offset_;
    }
    if (offset_ == text_.size()) return false;
    const std::size_t begin = offset_;
    while (offset_ < text_.size() && !is_blank(text_[offset_]) && text_[offset_] != '\n') ++offset_;
    token = text_.substr(begin, offset_ - begin);
    return true;
  }
  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::size_t remaining() const { return text_.size() - offset_; }

 private:
  std::string_view text_;
  std::size_t offset_ = 0;
  std::size_t line_;
};

/// Reads ASCII elements up to and including the vertex element.
void read_ascii_body(const std::string& file, const PlyHeader& header, std::string_view bytes,
                     const PlyElement& vertex, const std::vector<std::size_t>& column_of_property,
                     ParsedTable& table) {
  TokenCursor tokens(bytes.substr(header.body_offset), header.body_first_line);
  const std::size_t column_count = table.column_names.size();
  std::vector<double> row(column_count);
  std::string_view token;
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == &vertex;
    if (is_vertex) {
      // Every value takes at least two bytes (a digit and a separator): a bound on what can fit.
      const std::uint64_t fitting = tokens.remaining() / (2 * std::max<std::size_t>(1, element.properties.size())) + 1;
      table.values.reserve(std::min<std::uint64_t>(element.count, fitting) * column_count);
    }
    for (std::uint64_t item = 0; item < element.count; ++item) {
      for (std::size_t index = 0; index < element.properties.size(); ++index) {
        const PlyProperty& property = element.properties[index];
        if (!tokens.next(token)) throw_truncated(file, "ASCII", element, item);
        if (!is_vertex && !property.is_list) continue;  // a value that is not kept
        double value = 0.0;
        if (!parse_double(token, value)) {
          throw_input_error(file, tokens.line(), "non-numeric token " + quote_token(token));
        }
        if (!property.is_list) {
          row[column_of_property[index]] = value;
          continue;
        }
        const auto length = list_length(value);
        if (!length) throw_input_error(file, tokens.line(), "invalid list length " + quote_token(token));
        for (std::uint64_t entry = 0; entry < *length; ++entry) {
          if (!tokens.next(token)) throw_truncated(file, "ASCII", element, item);
        }
      }
      if (!is_vertex) continue;
      for (const std::size_t column : table.xyz_columns) {
        check_coordinate(file, tokens.line(), "", row[column]);
      }
      table.values.insert(table.values.end(), row.begin(), row.end());
    }
    if (is_vertex) return;
  }
}

}  // namespace

ParsedTable read_ply(const std::string& file, std::string_view bytes) {
  const PlyHeader header = parse_header(file, bytes);
  const PlyElement* vertex = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name != "vertex") continue;
    if (vertex != nullptr) throw_input_error(file, element.header_line, "second vertex element");
    vertex = &element;
  }
  if (vertex == nullptr) throw_input_error(file, 0, "no vertex element in the header");

  std::vector<std::size_t> column_of_property;
  ParsedTable table = vertex_columns(file, *vertex, column_of_property);
  if (header.format == PlyFormat::Ascii) {
    read_ascii_body(file, header, bytes, *vertex, column_of_property, table);
  } else {
    read_binary_body(file, header, bytes, *vertex, column_of_property, table);
  }
  return table;
}

}  // namespace vcm::detail
