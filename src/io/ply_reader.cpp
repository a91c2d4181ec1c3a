// src/io/ply_reader.cpp — PLY body decoding, ASCII and binary (the header: ply_header.cpp).
//
// Elements before the vertex element are walked over (lists included); elements after it are not
// read. No count from the header is used to allocate before it is checked against the bytes that
// are actually there.
#include "io/ply_reader.h"

#include "io/ply_header.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>

namespace vcm::detail {
namespace {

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
    case ScalarType::Int8:
      return load_scalar<std::int8_t>(bytes, swap_bytes);
    case ScalarType::UInt8:
      return load_scalar<std::uint8_t>(bytes, swap_bytes);
    case ScalarType::Int16:
      return load_scalar<std::int16_t>(bytes, swap_bytes);
    case ScalarType::UInt16:
      return load_scalar<std::uint16_t>(bytes, swap_bytes);
    case ScalarType::Int32:
      return load_scalar<std::int32_t>(bytes, swap_bytes);
    case ScalarType::UInt32:
      return load_scalar<std::uint32_t>(bytes, swap_bytes);
    case ScalarType::Float32:
      return load_scalar<float>(bytes, swap_bytes);
    case ScalarType::Float64:
      return load_scalar<double>(bytes, swap_bytes);
  }
  return 0.0;
}

/// A list length must be a whole number >= 0; returns it, or nullopt.
std::optional<std::uint64_t> list_length(double value) {
  if (!(value >= 0.0) || value > 1e18 || std::floor(value) != value) return std::nullopt;
  return static_cast<std::uint64_t>(value);
}

/// The scalar vertex properties, in header order, and where x y z are among them.
struct VertexColumns {
  std::vector<std::string> names;
  std::array<std::size_t, 3> xyz{0, 0, 0};
  std::vector<std::size_t> column_of_property;  //!< per property; npos for a (skipped) list
};

VertexColumns vertex_columns(const std::string& file, const PlyElement& vertex) {
  VertexColumns columns;
  std::array<bool, 3> found{false, false, false};
  constexpr std::array<std::string_view, 3> axis_names{"x", "y", "z"};
  for (const PlyProperty& property : vertex.properties) {
    const auto axis = std::find(axis_names.begin(), axis_names.end(), property.name);
    if (property.is_list) {
      if (axis != axis_names.end()) {
        throw_input_error(file, vertex.header_line,
                          quote_token(property.name) + " must be a scalar property");
      }
      columns.column_of_property.push_back(std::string_view::npos);
      continue;
    }
    if (axis != axis_names.end()) {
      const auto index = static_cast<std::size_t>(axis - axis_names.begin());
      columns.xyz[index] = columns.names.size();
      found[index] = true;
    }
    columns.column_of_property.push_back(columns.names.size());
    columns.names.push_back(property.name);
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis]) {
      throw_input_error(file, vertex.header_line,
                        "vertex element has no " + quote_token(axis_names[axis]) + " property");
    }
  }
  return columns;
}

[[noreturn]] void throw_truncated(const std::string& file, const char* body_kind,
                                  const PlyElement& element, std::uint64_t complete) {
  const std::string items =
      element.name == "vertex" ? "vertices" : quote_token(element.name) + " elements";
  throw_input_error(file, 0,
                    std::string("truncated ") + body_kind + " body: expected " +
                        std::to_string(element.count) + " " + items + ", file ends after " +
                        std::to_string(complete));
}

/// Reads binary elements up to and including the vertex element.
PointCloud read_binary_body(const std::string& file, const PlyHeader& header,
                            std::string_view bytes, const PlyElement& vertex,
                            const VertexColumns& columns) {
  const bool swap_bytes =
      (header.format == PlyFormat::BinaryBigEndian) != (std::endian::native == std::endian::big);
  const char* position = bytes.data() + header.body_offset;
  const char* const end = bytes.data() + bytes.size();
  const auto available = [&] { return static_cast<std::size_t>(end - position); };

  for (const PlyElement& element : header.elements) {
    std::size_t minimum_stride = 0;
    bool has_lists = false;
    for (const PlyProperty& property : element.properties) {
      has_lists = has_lists || property.is_list;
      minimum_stride += size_of(property.is_list ? property.length_type : property.type);
    }
    if (minimum_stride == 0) continue;  // an element without properties holds no bytes
    // At most `fitting` items fit in what is left; without lists that is exact.
    const std::uint64_t fitting = available() / minimum_stride;
    if (!has_lists && element.count > fitting) throw_truncated(file, "binary", element, fitting);
    const bool is_vertex = &element == &vertex;
    if (!is_vertex && !has_lists) {
      position += element.count * minimum_stride;
      continue;
    }
    // Row capacity: a partial vertex past `fitting` complete ones still has a row to go to.
    std::optional<PointCloudBuilder> builder;
    if (is_vertex) {
      builder.emplace(columns.names, columns.xyz,
                      std::min<std::uint64_t>(element.count, fitting + 1));
    }
    for (std::uint64_t item = 0; item < element.count; ++item) {
      for (std::size_t index = 0; index < element.properties.size(); ++index) {
        const PlyProperty& property = element.properties[index];
        if (!property.is_list) {
          const std::size_t size = size_of(property.type);
          if (available() < size) throw_truncated(file, "binary", element, item);
          if (is_vertex) {
            builder->set(item, columns.column_of_property[index],
                         decode(property.type, position, swap_bytes));
          }
          position += size;
          continue;
        }
        const std::size_t length_size = size_of(property.length_type);
        if (available() < length_size) throw_truncated(file, "binary", element, item);
        const auto length = list_length(decode(property.length_type, position, swap_bytes));
        if (!length) {
          throw_input_error(file, 0,
                            quote_token(element.name) + " " + std::to_string(item + 1) +
                                ": invalid list length in " + quote_token(property.name));
        }
        position += length_size;
        const std::size_t item_size = size_of(property.type);
        if (*length > available() / item_size) throw_truncated(file, "binary", element, item);
        position += *length * item_size;
      }
    }
    if (is_vertex) {
      PointCloud cloud = builder->finish(file, element.count);
      for (Eigen::Index row = 0; row < cloud.positions.rows(); ++row) {
        for (int axis = 0; axis < 3; ++axis) {
          if (std::isfinite(cloud.positions(row, axis))) continue;
          const std::string where =
              "vertex " + std::to_string(row + 1) + " of " + std::to_string(element.count) + ": ";
          check_coordinate(file, 0, where, cloud.positions(row, axis));
        }
      }
      return cloud;
    }
  }
  throw_input_error(file, 0, "no vertex element in the header");  // not reached: checked before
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
    while (offset_ < text_.size() && !is_blank(text_[offset_]) && text_[offset_] != '\n') {
      ++offset_;
    }
    token = text_.substr(begin, offset_ - begin);
    return true;
  }
  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::size_t remaining() const { return text_.size() - offset_; }
  [[nodiscard]] std::size_t offset() const { return offset_; }

 private:
  std::string_view text_;
  std::size_t offset_ = 0;
  std::size_t line_;
};

/// Walks the ASCII elements up to and including the vertex element, checking every token as
/// read_ply() does: begin_vertex(bytes left) when the vertex element starts, value(item, column,
/// v) for each scalar vertex value, vertex_done(position, bytes of the body read) after each
/// vertex's coordinates are checked.
template <class BeginVertex, class Value, class VertexDone>
void walk_ascii_body(const std::string& file, const PlyHeader& header, std::string_view bytes, const PlyElement& vertex,
                     const VertexColumns& columns, BeginVertex&& begin_vertex, Value&& value_of, VertexDone&& vertex_done) {
  TokenCursor tokens(bytes.substr(header.body_offset), header.body_first_line);
  std::string_view token;
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == &vertex;
    // An element without properties holds no tokens, whatever its count: walking it item by item
    // would spin through a forged count of 2^64 - 1 (the vertex element always has x y z).
    if (element.properties.empty()) continue;
    if (is_vertex) begin_vertex(tokens.remaining());
    std::array<double, 3> position{};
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
          const std::size_t column = columns.column_of_property[index];
          value_of(item, column, value);
          for (std::size_t axis = 0; axis < 3; ++axis) {
            if (columns.xyz[axis] == column) position[axis] = value;
          }
          continue;
        }
        const auto length = list_length(value);
        if (!length) {
          throw_input_error(file, tokens.line(), "invalid list length " + quote_token(token));
        }
        for (std::uint64_t entry = 0; entry < *length; ++entry) {
          if (!tokens.next(token)) throw_truncated(file, "ASCII", element, item);
        }
      }
      if (!is_vertex) continue;
      for (const double coordinate : position) {
        check_coordinate(file, tokens.line(), "", coordinate);
      }
      vertex_done(position, header.body_offset + tokens.offset());
    }
    if (is_vertex) return;
  }
  throw_input_error(file, 0, "no vertex element in the header");  // not reached: checked before
}

/// Reads ASCII elements up to and including the vertex element.
PointCloud read_ascii_body(const std::string& file, const PlyHeader& header, std::string_view bytes,
                           const PlyElement& vertex, const VertexColumns& columns) {
  std::optional<PointCloudBuilder> builder;
  walk_ascii_body(
      file, header, bytes, vertex, columns,
      [&](std::size_t remaining) {
        // Each value takes a character and a separator: k complete vertices of n values need
        // 2kn - 1 bytes, so k <= (remaining + 1) / 2n; one more row for a partial vertex.
        const std::size_t values_per_vertex = std::max<std::size_t>(1, vertex.properties.size());
        const std::uint64_t fitting = (remaining + 1) / (2 * values_per_vertex);
        builder.emplace(columns.names, columns.xyz, std::min<std::uint64_t>(vertex.count, fitting + 1));
      },
      [&](std::uint64_t item, std::size_t column, double value) { builder->set(item, column, value); },
      [](const std::array<double, 3>&, std::size_t) {});
  return builder->finish(file, vertex.count);
}

// The one vertex element, as read_ply() requires it.
const PlyElement& vertex_element(const std::string& file, const PlyHeader& header) {
  const PlyElement* vertex = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name != "vertex") continue;
    if (vertex != nullptr) throw_input_error(file, element.header_line, "second vertex element");
    vertex = &element;
  }
  if (vertex == nullptr) throw_input_error(file, 0, "no vertex element in the header");
  return *vertex;
}

}  // namespace

PointCloud read_ply(const std::string& file, std::string_view bytes) {
  const PlyHeader header = parse_ply_header(file, bytes);
  const PlyElement& vertex = vertex_element(file, header);
  const VertexColumns columns = vertex_columns(file, vertex);
  if (header.format == PlyFormat::Ascii) {
    return read_ascii_body(file, header, bytes, vertex, columns);
  }
  return read_binary_body(file, header, bytes, vertex, columns);
}

bool for_each_ascii_ply_position(const std::string& file, std::string_view bytes,
                                 const std::function<void(const std::array<double, 3>&, std::size_t)>& visit) {
  const PlyHeader header = parse_ply_header(file, bytes);
  if (header.format != PlyFormat::Ascii) return false;
  const PlyElement& vertex = vertex_element(file, header);
  const VertexColumns columns = vertex_columns(file, vertex);
  walk_ascii_body(
      file, header, bytes, vertex, columns, [](std::size_t) {}, [](std::uint64_t, std::size_t, double) {}, visit);
  return true;
}

std::array<double, 3> PlyVertexRecords::position(std::string_view bytes, std::uint64_t index) const {
  const char* record = bytes.data() + first_byte + index * stride;
  return {decode(xyz_type[0], record + xyz_offset[0], swap_bytes), decode(xyz_type[1], record + xyz_offset[1], swap_bytes),
          decode(xyz_type[2], record + xyz_offset[2], swap_bytes)};
}

std::optional<PlyVertexRecords> ply_vertex_records(const std::string& file, std::string_view bytes) {
  const PlyHeader header = parse_ply_header(file, bytes);
  // ASCII, or not one vertex element: read_ply() reads it, or says what is wrong.
  const auto vertex_elements = std::count_if(header.elements.begin(), header.elements.end(),
                                             [](const PlyElement& element) { return element.name == "vertex"; });
  if (header.format == PlyFormat::Ascii || vertex_elements != 1) return std::nullopt;
  // The vertex properties are checked before the body, as read_ply() does.
  const auto vertex = std::find_if(header.elements.begin(), header.elements.end(),
                                   [](const PlyElement& element) { return element.name == "vertex"; });
  const VertexColumns columns = vertex_columns(file, *vertex);
  PlyVertexRecords records;
  records.swap_bytes = (header.format == PlyFormat::BinaryBigEndian) != (std::endian::native == std::endian::big);
  std::size_t position = header.body_offset;
  for (const PlyElement& element : header.elements) {
    std::size_t stride = 0;
    for (const PlyProperty& property : element.properties) {
      if (property.is_list) return std::nullopt;
      stride += size_of(property.type);
    }
    if (stride == 0) continue;
    const std::uint64_t fitting = (bytes.size() - std::min(position, bytes.size())) / stride;
    if (element.count > fitting) throw_truncated(file, "binary", element, fitting);
    if (element.name != "vertex") {
      position += element.count * stride;
      continue;
    }
    std::size_t offset = 0;
    for (std::size_t index = 0; index < element.properties.size(); ++index) {
      const PlyProperty& property = element.properties[index];
      for (std::size_t axis = 0; axis < 3; ++axis) {
        if (columns.column_of_property[index] != columns.xyz[axis]) continue;
        records.xyz_offset[axis] = offset;
        records.xyz_type[axis] = property.type;
      }
      offset += size_of(property.type);
    }
    records.first_byte = position;
    records.stride = stride;
    records.count = element.count;
    return records;
  }
  // A vertex element without properties: read_ply() says what is wrong with it.
  return std::nullopt;
}

}  // namespace vcm::detail
