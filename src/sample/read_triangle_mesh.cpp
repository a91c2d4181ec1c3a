// src/sample/read_triangle_mesh.cpp — OFF, PLY and STL triangle meshes (vertices and faces).
//
// The whole file is read at once (io/read_support.h). Counts in headers are never trusted for an
// allocation: vectors grow with what is actually read, so a lying header ends as "truncated".
#include "vcm/sample/read_triangle_mesh.h"

#include "io/ply_header.h"
#include "io/read_support.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

namespace vcm {
namespace {

using detail::throw_input_error;

/// An index for a message: "12", or "1.5" when it is not whole.
std::string shown(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

/// What the readers collect; checked and turned into a TriangleMesh by finish().
struct MeshBuilder {
  std::vector<double> coordinates;  // x y z per vertex
  std::vector<int> corners;         // 3 per triangle

  [[nodiscard]] std::size_t vertex_count() const { return coordinates.size() / 3; }

  /// Adds a polygon as a fan (0, i, i+1); checks the indices against the vertices read so far.
  void add_polygon(const std::string& file, std::size_t line, const std::vector<double>& indices) {
    if (indices.size() < 3)
      throw_input_error(file, line, "a face needs at least 3 vertices, got " +
                                        std::to_string(indices.size()));
    for (const double index : indices)
      if (!(index >= 0.0) || index >= static_cast<double>(vertex_count()) || std::floor(index) != index)
        throw_input_error(file, line, "face index " + shown(index) + " out of range (" +
                                          std::to_string(vertex_count()) + " vertices)");
    for (std::size_t i = 1; i + 1 < indices.size(); ++i)
      for (const double index : {indices[0], indices[i], indices[i + 1]})
        corners.push_back(static_cast<int>(index));
  }

  [[nodiscard]] TriangleMesh finish(const std::string& file) const {
    if (vertex_count() < 3) throw_input_error(file, 0, "fewer than 3 vertices");
    if (corners.empty()) throw_input_error(file, 0, "no faces");
    for (std::size_t i = 0; i < coordinates.size(); ++i)
      detail::check_coordinate(file, 0, "vertex " + std::to_string(i / 3) + ": ", coordinates[i]);
    TriangleMesh mesh;
    mesh.vertices = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        coordinates.data(), static_cast<Eigen::Index>(vertex_count()), 3);
    mesh.triangles = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);
    return mesh;
  }
};

double number(const std::string& file, std::size_t line, std::string_view token) {
  double value = 0.0;
  if (!detail::parse_double(token, value))
    throw_input_error(file, line, "non-numeric token " + detail::quote_token(token));
  return value;
}

/// The next line with text in it, its '#' comment removed.
bool next_content_line(detail::LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    line = detail::trim_blanks(line.substr(0, line.find('#')));
    if (!line.empty()) return true;
  }
  return false;
}

/// .off: "[ST][C][N]OFF [V F E]", "V F E", V vertex lines, F face lines.
TriangleMesh read_off(const std::string& file, std::string_view text) {
  detail::LineReader lines(text);
  std::string_view line, rest, token;
  if (!next_content_line(lines, line)) throw_input_error(file, 0, "empty file");
  rest = line;
  if (!detail::next_token(rest, token) || token.size() < 3 || token.substr(token.size() - 3) != "OFF")
    throw_input_error(file, lines.line_number(), "expected an 'OFF' header, got " + detail::quote_token(line));
  std::vector<double> counts;
  while (detail::next_token(rest, token)) counts.push_back(number(file, lines.line_number(), token));
  if (counts.empty()) {
    if (!next_content_line(lines, line)) throw_input_error(file, 0, "no counts line after 'OFF'");
    rest = line;
    while (detail::next_token(rest, token)) counts.push_back(number(file, lines.line_number(), token));
  }
  if (counts.size() < 2 || counts[0] < 0 || counts[1] < 0)
    throw_input_error(file, lines.line_number(), "expected the counts 'V F E'");
  const auto vertex_total = static_cast<std::uint64_t>(counts[0]);
  const auto face_total = static_cast<std::uint64_t>(counts[1]);
  MeshBuilder builder;
  builder.coordinates.reserve(3 * std::min<std::uint64_t>(vertex_total, text.size() / 6));
  for (std::uint64_t v = 0; v < vertex_total; ++v) {
    if (!next_content_line(lines, line))
      throw_input_error(file, 0, "truncated: expected " + std::to_string(vertex_total) +
                                     " vertices, file ends after " + std::to_string(v));
    rest = line;
    for (int axis = 0; axis < 3; ++axis) {
      if (!detail::next_token(rest, token))
        throw_input_error(file, lines.line_number(), "a vertex needs 3 coordinates");
      builder.coordinates.push_back(number(file, lines.line_number(), token));
    }
  }
  std::vector<double> indices;
  for (std::uint64_t f = 0; f < face_total; ++f) {
    if (!next_content_line(lines, line))
      throw_input_error(file, 0, "truncated: expected " + std::to_string(face_total) +
                                     " faces, file ends after " + std::to_string(f));
    rest = line;
    if (!detail::next_token(rest, token)) throw_input_error(file, lines.line_number(), "empty face");
    const double corner_count = number(file, lines.line_number(), token);
    if (!(corner_count >= 0.0) || corner_count > 1e6)
      throw_input_error(file, lines.line_number(), "bad face size " + detail::quote_token(token));
    indices.clear();
    for (int k = 0; k < static_cast<int>(corner_count); ++k) {
      if (!detail::next_token(rest, token))
        throw_input_error(file, lines.line_number(), "face has fewer indices than its size");
      indices.push_back(number(file, lines.line_number(), token));
    }  // anything after the indices is a colour
    builder.add_polygon(file, lines.line_number(), indices);
  }
  return builder.finish(file);
}

/// Reads the values of a PLY body one by one, ASCII or binary.
class PlyBody {
 public:
  PlyBody(const std::string& file, const detail::PlyHeader& header, std::string_view bytes)
      : file_(file), ascii_(header.format == detail::PlyFormat::Ascii),
        swap_((header.format == detail::PlyFormat::BinaryBigEndian) != (std::endian::native == std::endian::big)),
        body_(bytes.substr(header.body_offset)), lines_(body_), line_offset_(header.body_first_line - 1) {}

  double next(detail::ScalarType type) {
    if (ascii_) {
      std::string_view token;
      while (!detail::next_token(rest_, token))
        if (!lines_.next(rest_)) throw_input_error(file_, 0, "truncated ascii body");
      return number(file_, line_offset_ + lines_.line_number(), token);
    }
    const std::size_t size = detail::size_of(type);
    if (position_ + size > body_.size()) throw_input_error(file_, 0, "truncated binary body");
    std::array<unsigned char, 8> raw{};
    std::memcpy(raw.data(), body_.data() + position_, size);
    position_ += size;
    if (swap_) std::reverse(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(size));
    return decode(type, raw.data());
  }

 private:
  template <class Scalar>
  static double load(const unsigned char* raw) {
    Scalar value{};
    std::memcpy(&value, raw, sizeof(Scalar));
    return static_cast<double>(value);
  }
  static double decode(detail::ScalarType type, const unsigned char* raw) {
    using detail::ScalarType;
    switch (type) {
      case ScalarType::Int8: return load<std::int8_t>(raw);
      case ScalarType::UInt8: return load<std::uint8_t>(raw);
      case ScalarType::Int16: return load<std::int16_t>(raw);
      case ScalarType::UInt16: return load<std::uint16_t>(raw);
      case ScalarType::Int32: return load<std::int32_t>(raw);
      case ScalarType::UInt32: return load<std::uint32_t>(raw);
      case ScalarType::Float32: return load<float>(raw);
      case ScalarType::Float64: return load<double>(raw);
    }
    return 0.0;
  }

  const std::string& file_;
  bool ascii_;
  bool swap_;
  std::string_view body_;
  std::size_t position_ = 0;  // binary
  detail::LineReader lines_;  // ascii
  std::string_view rest_;
  std::size_t line_offset_;
};

/// .ply: the "vertex" element's x y z and the "face" element's index lists.
TriangleMesh read_ply_mesh(const std::string& file, std::string_view bytes) {
  const detail::PlyHeader header = detail::parse_ply_header(file, bytes);
  const auto find = [&](const char* name) -> const detail::PlyElement* {
    for (const detail::PlyElement& element : header.elements)
      if (element.name == name) return &element;
    return nullptr;
  };
  const detail::PlyElement* vertex = find("vertex");
  const detail::PlyElement* face = find("face");
  if (vertex == nullptr) throw_input_error(file, 0, "no 'vertex' element");
  if (face == nullptr) throw_input_error(file, 0, "no 'face' element");
  std::array<std::optional<std::size_t>, 3> xyz;
  for (std::size_t p = 0; p < vertex->properties.size(); ++p)
    for (std::size_t axis = 0; axis < 3; ++axis)
      if (!vertex->properties[p].is_list && vertex->properties[p].name == std::string(1, "xyz"[axis]))
        xyz[axis] = p;
  if (!xyz[0] || !xyz[1] || !xyz[2])
    throw_input_error(file, vertex->header_line, "vertex element needs scalar x, y and z");
  std::optional<std::size_t> index_list;  // the named list, else the first list
  for (const bool need_name : {true, false})
    for (std::size_t p = 0; p < face->properties.size() && !index_list; ++p) {
      const detail::PlyProperty& property = face->properties[p];
      if (property.is_list && (!need_name || property.name == "vertex_indices" || property.name == "vertex_index"))
        index_list = p;
    }
  if (!index_list) throw_input_error(file, face->header_line, "face element has no index list");

  PlyBody body(file, header, bytes);
  MeshBuilder builder;
  std::vector<double> indices;
  const std::size_t last = static_cast<std::size_t>(std::max(vertex, face) - header.elements.data());
  for (std::size_t e = 0; e <= last; ++e) {  // elements after both are not read
    const detail::PlyElement& element = header.elements[e];
    const bool is_vertex = &element == vertex, is_face = &element == face;
    if (is_vertex) builder.coordinates.reserve(3 * std::min<std::uint64_t>(element.count, bytes.size() / 3));
    if (is_face && face < vertex)
      throw_input_error(file, face->header_line, "the face element must follow the vertex element");
    for (std::uint64_t item = 0; item < element.count; ++item) {
      std::array<double, 3> position{};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const detail::PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          const double value = body.next(property.type);
          for (std::size_t axis = 0; axis < 3; ++axis)
            if (is_vertex && xyz[axis] == p) position[axis] = value;
          continue;
        }
        const double length = body.next(property.length_type);
        if (!(length >= 0.0) || length > 1e6 || std::floor(length) != length)
          throw_input_error(file, 0, "bad list length in element '" + element.name + "'");
        if (is_face && p == *index_list) indices.clear();
        for (int k = 0; k < static_cast<int>(length); ++k) {
          const double value = body.next(property.type);
          if (is_face && p == *index_list) indices.push_back(value);
        }
      }
      if (is_vertex) builder.coordinates.insert(builder.coordinates.end(), position.begin(), position.end());
      if (is_face) builder.add_polygon(file, 0, indices);
    }
  }
  return builder.finish(file);
}

std::uint32_t swap_bytes(std::uint32_t value) {
  return (value >> 24) | ((value >> 8) & 0xff00u) | ((value << 8) & 0xff0000u) | (value << 24);
}

/// .stl: binary when the size is exactly 84 + 50 n for the n stored at byte 80, else ASCII.
TriangleMesh read_stl(const std::string& file, std::string_view bytes) {
  MeshBuilder builder;
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = swap_bytes(count);
    if (bytes.size() == 84 + 50 * std::uint64_t{count}) {
      for (std::uint32_t t = 0; t < count; ++t) {
        const char* record = bytes.data() + 84 + 50 * std::size_t{t};
        for (int k = 0; k < 9; ++k) {  // skip the 3 floats of the facet normal
          float value = 0.0f;
          std::memcpy(&value, record + 12 + 4 * k, 4);
          if constexpr (std::endian::native == std::endian::big)
            value = std::bit_cast<float>(swap_bytes(std::bit_cast<std::uint32_t>(value)));
          builder.coordinates.push_back(value);
        }
        const auto first = static_cast<double>(builder.vertex_count() - 3);
        builder.add_polygon(file, 0, {first, first + 1, first + 2});
      }
      return builder.finish(file);
    }
  }
  detail::LineReader lines(bytes);
  std::string_view line, rest, token;
  if (!lines.next(line) || detail::trim_blanks(line).substr(0, 5) != "solid")
    throw_input_error(file, 0, "neither binary STL (size is not 84 + 50 × count) nor ASCII ('solid')");
  while (lines.next(line)) {
    rest = line;
    if (!detail::next_token(rest, token) || token != "vertex") continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (!detail::next_token(rest, token))
        throw_input_error(file, lines.line_number(), "'vertex' needs 3 coordinates");
      builder.coordinates.push_back(number(file, lines.line_number(), token));
    }
    if (builder.vertex_count() % 3 == 0) {
      const auto first = static_cast<double>(builder.vertex_count() - 3);
      builder.add_polygon(file, lines.line_number(), {first, first + 1, first + 2});
    }
  }
  if (builder.vertex_count() % 3 != 0)
    throw_input_error(file, 0, "the number of 'vertex' lines is not a multiple of 3");
  return builder.finish(file);
}

}  // namespace

TriangleMesh read_triangle_mesh(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  TriangleMesh (*reader)(const std::string&, std::string_view) = nullptr;
  if (extension == ".off") reader = read_off;
  else if (extension == ".ply") reader = read_ply_mesh;
  else if (extension == ".stl") reader = read_stl;
  else
    throw_input_error(path, 0, "unknown mesh extension '" + extension + "' (accepted: .off .ply .stl)");
  const detail::FileBytes bytes = detail::load_file(path);
  return reader(path, bytes.view());
}

}  // namespace vcm
