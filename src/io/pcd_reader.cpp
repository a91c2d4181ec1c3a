// src/io/pcd_reader.cpp — PCD body decoding: ASCII, binary, binary_compressed (the header:
// pcd_header.cpp).
//
// Every count of the header has been checked against the file's size before anything is
// allocated from it. Binary values are little-endian (what PCL writes on every machine it runs
// on). binary_compressed holds two uint32 (compressed size, uncompressed size), then LZF data
// that expands to the fields one after the other: all points' values of the first field, then of
// the second, ... ("_" padding fields are not stored there), the layout of PCL's
// PCDWriter::writeBinaryCompressed.
#include "io/pcd_reader.h"

#include "io/lzf.h"
#include "io/pcd_header.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <unordered_set>

namespace vcm::detail {
namespace {

/// Where one value of a point lies and which column it fills.
struct ValueSlot {
  char type = 'F';
  std::size_t size = 4;
  std::size_t column = 0;         //!< builder column; npos for a padding ("_") value
  int axis = -1;                  //!< 0, 1, 2 for x, y, z, -1 otherwise
  std::size_t field_start = 0;    //!< bytes before the slot's field in one point's record
  std::size_t element_start = 0;  //!< bytes before this value within its field (element × size)
  std::size_t field_bytes = 0;    //!< SIZE × COUNT of the slot's field
};

/// The output columns and the value slots in the order of the values in a point.
struct PcdLayout {
  std::vector<std::string> column_names;
  std::array<std::size_t, 3> xyz{0, 0, 0};
  std::vector<ValueSlot> slots;
  std::size_t point_bytes = 0;  //!< bytes per point (binary_compressed: without "_" fields)
};

PcdLayout layout_of(const std::string& file, const PcdHeader& header) {
  constexpr std::array<std::string_view, 3> axis_names{"x", "y", "z"};
  constexpr std::array<std::string_view, 3> normal_names{"normal_x", "normal_y", "normal_z"};
  constexpr std::array<std::string_view, 3> normal_columns{"nx", "ny", "nz"};
  const bool compressed = header.encoding == PcdEncoding::BinaryCompressed;
  PcdLayout layout;
  std::array<bool, 3> found{false, false, false};
  std::unordered_set<std::string> names_seen;  // a COUNT of 60000 gives as many names
  for (const PcdField& field : header.fields) {
    const bool padding = field.name == "_";
    if (compressed && padding) continue;  // not stored in the compressed layout
    const auto axis = std::find(axis_names.begin(), axis_names.end(), field.name);
    const auto normal = std::find(normal_names.begin(), normal_names.end(), field.name);
    if (axis != axis_names.end() && field.count != 1) {
      throw_input_error(file, header.fields_line,
                        "field " + quote_token(field.name) + " must have COUNT 1, not " +
                            std::to_string(field.count));
    }
    // PCL packs the colour of "rgb" / "rgba" as 4 bytes 0xAARRGGBB, typed F or U: read the bits as
    // an unsigned integer, so that the value is the packed colour, not a meaningless float.
    const bool packed_colour = (field.name == "rgb" || field.name == "rgba") && field.size == 4;
    const std::size_t field_bytes = field.size * field.count;  // bounded: see parse_pcd_header
    for (std::uint64_t element = 0; element < field.count; ++element) {
      ValueSlot slot;
      slot.type = packed_colour ? 'U' : field.type;
      slot.size = field.size;
      slot.field_start = layout.point_bytes;
      slot.element_start = element * field.size;
      slot.field_bytes = field_bytes;
      slot.column = std::string_view::npos;
      if (!padding) {
        std::string name = field.name;
        if (normal != normal_names.end() && field.count == 1) {
          name =
              std::string(normal_columns[static_cast<std::size_t>(normal - normal_names.begin())]);
        } else if (field.count > 1) {
          name.append("_").append(std::to_string(element));  // not "_" + ...: GCC 12 -Wrestrict
        }
        if (!names_seen.insert(name).second) {
          throw_input_error(
              file, header.fields_line,
              "two fields give the column " + quote_token(name) +
                  (name == field.name ? "" : " (from " + quote_token(field.name) + ")"));
        }
        if (axis != axis_names.end()) {
          slot.axis = static_cast<int>(axis - axis_names.begin());
          layout.xyz[static_cast<std::size_t>(slot.axis)] = layout.column_names.size();
          found[static_cast<std::size_t>(slot.axis)] = true;
        }
        slot.column = layout.column_names.size();
        layout.column_names.push_back(std::move(name));
      }
      layout.slots.push_back(slot);
    }
    layout.point_bytes += field_bytes;
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis]) {
      throw_input_error(
          file, header.fields_line,
          "FIELDS has no " + quote_token(axis_names[axis]) + " field (x, y and z are needed)");
    }
  }
  return layout;
}

template <class Scalar>
double load_little_endian(const unsigned char* bytes) {
  std::array<unsigned char, sizeof(Scalar)> raw{};
  std::memcpy(raw.data(), bytes, sizeof(Scalar));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  Scalar value{};
  std::memcpy(&value, raw.data(), sizeof(Scalar));
  return static_cast<double>(value);
}

/// One binary value widened to double (exact except 64-bit integers beyond 2^53).
double decode(char type, std::size_t size, const unsigned char* bytes) {
  if (type == 'F') {
    return size == 4 ? load_little_endian<float>(bytes) : load_little_endian<double>(bytes);
  }
  const bool is_signed = type == 'I';
  switch (size) {
    case 1:
      return is_signed ? load_little_endian<std::int8_t>(bytes)
                       : load_little_endian<std::uint8_t>(bytes);
    case 2:
      return is_signed ? load_little_endian<std::int16_t>(bytes)
                       : load_little_endian<std::uint16_t>(bytes);
    case 4:
      return is_signed ? load_little_endian<std::int32_t>(bytes)
                       : load_little_endian<std::uint32_t>(bytes);
    default:
      return is_signed ? load_little_endian<std::int64_t>(bytes)
                       : load_little_endian<std::uint64_t>(bytes);
  }
}

/// value rounded to the nearest float (ties to even), ±inf beyond the float range: what an ASCII
/// value of an F 4 field is, as PCL reads it. Spelled out because a double → float conversion out
/// of range is undefined behaviour in C++.
double round_to_float(double value) {
  constexpr double halfway_past_float_max = 0x1.ffffffp127;  // FLT_MAX + half its ulp
  if (std::fabs(value) >= halfway_past_float_max) {
    return std::copysign(std::numeric_limits<double>::infinity(), value);
  }
  return static_cast<double>(static_cast<float>(value));
}

/// Counts the points dropped for a NaN coordinate, rejects infinite ones, and finishes the cloud.
class PointFilter {
 public:
  PointFilter(const std::string& file, std::uint64_t points) : file_(file), points_(points) {}

  /// Whether the point with these coordinates is kept; @throws InputError for ±inf.
  /// @param[in] line   line of the point in an ASCII file, 0 in a binary one
  /// @param[in] index  0-based index of the point in the file
  bool keep(const std::array<double, 3>& position, std::size_t line, std::uint64_t index) {
    if (std::isnan(position[0]) || std::isnan(position[1]) || std::isnan(position[2])) {
      ++skipped_;
      return false;
    }
    for (const double coordinate : position) {
      if (std::isfinite(coordinate)) continue;
      const std::string where = line != 0 ? std::string()
                                          : "point " + std::to_string(index + 1) + " of " +
                                                std::to_string(points_) + ": ";
      check_coordinate(file_, line, where, coordinate);
    }
    return true;
  }

  PointCloud finish(PointCloudBuilder& builder, std::size_t kept) const {
    check_kept(kept);
    PointCloud cloud = builder.finish(file_, kept);
    report();
    return cloud;
  }

  /// @throws InputError when NaN points were skipped and fewer than 4 are left.
  void check_kept(std::uint64_t kept) const {
    if (skipped_ > 0 && kept < 4) {
      throw_input_error(file_, 0,
                        std::to_string(kept) + " points with finite x y z (" +
                            std::to_string(skipped_) +
                            " with a NaN coordinate skipped), at least 4 are needed");
    }
  }

  /// The stderr line about the skipped points, if any.
  void report() const {
    if (skipped_ > 0) {
      std::fprintf(stderr, "[vcm] %s: skipped %llu of %llu points whose x, y or z is NaN\n",
                   file_.c_str(), static_cast<unsigned long long>(skipped_),
                   static_cast<unsigned long long>(points_));
    }
  }

 private:
  const std::string& file_;
  std::uint64_t points_;
  std::uint64_t skipped_ = 0;
};

/// Decodes points from binary data: one point's record after the other (DATA binary), or one
/// field's values for every point after the other (binary_compressed, once expanded).
/// @pre data holds header.points × layout.point_bytes bytes
PointCloud decode_binary_points(const std::string& file, const PcdHeader& header,
                                const PcdLayout& layout, const unsigned char* data,
                                bool field_after_field) {
  // Per kept slot: the offset of its value in point 0 and the step to the next point. Field
  // after field, the fields before a slot's take field_start bytes of every point.
  struct Source {
    std::size_t column;
    int axis;
    char type;
    std::size_t size;
    std::size_t offset;
    std::size_t stride;
  };
  std::vector<Source> sources;
  for (const ValueSlot& slot : layout.slots) {
    if (slot.column == std::string_view::npos) continue;
    const std::size_t offset = field_after_field
                                   ? slot.field_start * header.points + slot.element_start
                                   : slot.field_start + slot.element_start;
    const std::size_t stride = field_after_field ? slot.field_bytes : layout.point_bytes;
    sources.push_back({slot.column, slot.axis, slot.type, slot.size, offset, stride});
  }

  PointCloudBuilder builder(layout.column_names, layout.xyz, header.points);
  PointFilter filter(file, header.points);
  std::size_t kept = 0;
  std::array<double, 3> position{};
  for (std::uint64_t point = 0; point < header.points; ++point) {
    for (const Source& source : sources) {
      const double value =
          decode(source.type, source.size, data + source.offset + point * source.stride);
      builder.set(kept, source.column, value);
      if (source.axis >= 0) position[static_cast<std::size_t>(source.axis)] = value;
    }
    if (filter.keep(position, 0, point)) ++kept;
  }
  return filter.finish(builder, kept);
}

void check_binary_size(const std::string& file, const PcdHeader& header, const PcdLayout& layout,
                       std::string_view bytes) {
  const std::size_t available = bytes.size() - header.data_offset;
  const std::uint64_t whole_points = available / layout.point_bytes;
  if (header.points > whole_points) {
    throw_input_error(file, 0,
                      "truncated binary data: expected " + std::to_string(header.points) +
                          " points of " + std::to_string(layout.point_bytes) +
                          " bytes, the file ends after " + std::to_string(whole_points));
  }
}

PointCloud read_binary(const std::string& file, const PcdHeader& header, const PcdLayout& layout,
                       std::string_view bytes) {
  check_binary_size(file, header, layout, bytes);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + header.data_offset);
  return decode_binary_points(file, header, layout, data, false);
}

std::uint32_t load_uint32(const char* bytes) {
  return static_cast<std::uint32_t>(
      load_little_endian<std::uint32_t>(reinterpret_cast<const unsigned char*>(bytes)));
}

PointCloud read_binary_compressed(const std::string& file, const PcdHeader& header,
                                  const PcdLayout& layout, std::string_view bytes) {
  std::string_view data = bytes.substr(header.data_offset);
  if (data.size() < 8) {
    throw_input_error(file, 0,
                      "truncated binary_compressed data: the file ends before the compressed and "
                      "uncompressed sizes (8 bytes after the DATA line)");
  }
  const std::uint32_t compressed_size = load_uint32(data.data());
  const std::uint32_t uncompressed_size = load_uint32(data.data() + 4);
  data.remove_prefix(8);
  if (compressed_size > data.size()) {
    throw_input_error(file, 0,
                      "truncated binary_compressed data: compressed size " +
                          std::to_string(compressed_size) + " bytes, the file has " +
                          std::to_string(data.size()) + " after the sizes");
  }
  // POINTS x bytes per point, without overflowing, must be the uncompressed size.
  const std::uint64_t expected =
      header.points <= std::numeric_limits<std::uint32_t>::max() / layout.point_bytes
          ? header.points * layout.point_bytes
          : std::numeric_limits<std::uint64_t>::max();
  if (expected != uncompressed_size) {
    throw_input_error(file, 0,
                      "binary_compressed uncompressed size " + std::to_string(uncompressed_size) +
                          " bytes differs from POINTS " + std::to_string(header.points) + " x " +
                          std::to_string(layout.point_bytes) + " bytes per point");
  }
  if (uncompressed_size / lzf_max_expansion > compressed_size) {
    throw_input_error(file, 0,
                      "binary_compressed uncompressed size " + std::to_string(uncompressed_size) +
                          " bytes cannot come from " + std::to_string(compressed_size) +
                          " bytes of LZF data (at most " + std::to_string(lzf_max_expansion) +
                          " bytes per byte)");
  }
  std::unique_ptr<unsigned char[]> expanded;
  try {
    expanded = std::make_unique_for_overwrite<unsigned char[]>(uncompressed_size);
  } catch (const std::bad_alloc&) {
    throw_input_error(file, 0,
                      "binary_compressed data too large to expand in memory (" +
                          std::to_string(uncompressed_size) + " bytes)");
  }
  const LzfResult result =
      lzf_decompress({reinterpret_cast<const unsigned char*>(data.data()), compressed_size},
                     {expanded.get(), uncompressed_size});
  if (!result.ok) {
    throw_input_error(file, 0,
                      "corrupt binary_compressed data at byte " +
                          std::to_string(result.input_offset) + " of " +
                          std::to_string(compressed_size) + ": " + result.problem);
  }
  return decode_binary_points(file, header, layout, expanded.get(), true);
}

PointCloud read_ascii(const std::string& file, const PcdHeader& header, const PcdLayout& layout,
                      std::string_view bytes) {
  const std::string_view text = bytes.substr(header.data_offset);
  // One point per non-blank line, and n values take at least 2n - 1 characters: both bound the
  // rows to allocate (one more for a partial point that fails).
  std::size_t data_lines = 0;
  std::string_view line;
  for (LineReader scan(text); scan.next(line);) data_lines += !trim_blanks(line).empty();
  const std::size_t values_per_point = layout.slots.size();
  const std::size_t fitting = (text.size() + 1) / (2 * values_per_point) + 1;
  PointCloudBuilder builder(layout.column_names, layout.xyz,
                            std::min<std::uint64_t>(header.points, std::min(data_lines, fitting)));
  PointFilter filter(file, header.points);

  LineReader lines(text);
  std::uint64_t point = 0;
  std::size_t kept = 0;
  std::array<double, 3> position{};
  while (lines.next(line)) {
    const std::size_t line_number = header.data_line + lines.line_number();
    std::string_view rest = line;
    std::string_view token;
    std::size_t count = 0;
    while (next_token(rest, token)) {
      if (count == 0 && point == header.points) {
        throw_input_error(file, line_number,
                          "more data lines than POINTS (" + std::to_string(header.points) + ")");
      }
      if (count < values_per_point) {
        const ValueSlot& slot = layout.slots[count];
        double value = 0.0;
        if (slot.column != std::string_view::npos) {
          if (!parse_double(token, value)) {
            throw_input_error(file, line_number, "non-numeric token " + quote_token(token));
          }
          if (slot.type == 'F' && slot.size == 4) value = round_to_float(value);
          builder.set(kept, slot.column, value);
          if (slot.axis >= 0) position[static_cast<std::size_t>(slot.axis)] = value;
        }
      }
      ++count;
    }
    if (count == 0) continue;  // a blank line
    if (count != values_per_point) {
      throw_input_error(file, line_number,
                        "expected " + std::to_string(values_per_point) +
                            " values per point (FIELDS x COUNT), got " + std::to_string(count));
    }
    if (filter.keep(position, line_number, point)) ++kept;
    ++point;
  }
  if (point < header.points) {
    throw_input_error(file, 0,
                      "truncated ascii data: expected " + std::to_string(header.points) +
                          " points, the file ends after " + std::to_string(point));
  }
  return filter.finish(builder, kept);
}

}  // namespace

PointCloud read_pcd(const std::string& file, std::string_view bytes) {
  const PcdHeader header = parse_pcd_header(file, bytes);
  const PcdLayout layout = layout_of(file, header);
  if (header.points == 0) throw_input_error(file, 0, "no points");
  switch (header.encoding) {
    case PcdEncoding::Ascii:
      return read_ascii(file, header, layout, bytes);
    case PcdEncoding::Binary:
      return read_binary(file, header, layout, bytes);
    case PcdEncoding::BinaryCompressed:
      return read_binary_compressed(file, header, layout, bytes);
  }
  throw_input_error(file, 0, "unknown DATA encoding");  // not reached: parse_encoding checks
}

std::optional<std::uint64_t> for_each_binary_pcd_position(const std::string& file, std::string_view bytes,
                                                         const PcdPositionConsumer& add) {
  const PcdHeader header = parse_pcd_header(file, bytes);
  const PcdLayout layout = layout_of(file, header);
  if (header.points == 0) throw_input_error(file, 0, "no points");
  if (header.encoding != PcdEncoding::Binary) return std::nullopt;
  check_binary_size(file, header, layout, bytes);
  std::array<const ValueSlot*, 3> axes{};
  for (const ValueSlot& slot : layout.slots)
    if (slot.axis >= 0) axes[static_cast<std::size_t>(slot.axis)] = &slot;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + header.data_offset);
  PointFilter filter(file, header.points);
  std::uint64_t kept = 0;
  std::array<double, 3> position{};
  for (std::uint64_t point = 0; point < header.points; ++point) {
    const unsigned char* record = data + point * layout.point_bytes;
    for (std::size_t axis = 0; axis < 3; ++axis)
      position[axis] = decode(axes[axis]->type, axes[axis]->size, record + axes[axis]->field_start + axes[axis]->element_start);
    if (!filter.keep(position, 0, point)) continue;
    ++kept;
    add(position, header.data_offset + (point + 1) * layout.point_bytes);
  }
  filter.check_kept(kept);
  if (kept == 0) throw_input_error(file, 0, "no points");
  if (kept < 4) throw_input_error(file, 0, std::to_string(kept) + " points, at least 4 are needed");
  filter.report();
  return kept;
}

}  // namespace vcm::detail
