// src/io/las_reader.cpp — LAS header checks and point records (las_reader.h), from the ASPRS LAS
// 1.4 R15 specification (the offsets: las_format.h).
//
// Every field that places or counts something (header size, offset to point data, record length,
// point count) is checked against the file's size before anything is read or allocated from it,
// so a forged header costs at most the file's own size. The checks run in file order, so the
// first problem is the one reported.
#include "io/las_reader.h"

#include "io/las_format.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace vcm::detail {
namespace {

template <class Scalar>
Scalar load(std::string_view bytes, std::size_t at) {
  std::array<char, sizeof(Scalar)> raw{};
  std::memcpy(raw.data(), bytes.data() + at, sizeof(Scalar));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  return std::bit_cast<Scalar>(raw);
}

std::string version_text(unsigned major, unsigned minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}

/// The signature, the version, and enough bytes for that version's header.
/// @return the minor version (the major one is 1)
unsigned check_signature_and_version(const std::string& file, std::string_view bytes) {
  const std::size_t smallest_header = las::header_size(0);
  if (bytes.size() >= las::signature.size() &&
      bytes.substr(0, las::signature.size()) != las::signature) {
    throw_input_error(file, 0,
                      "not a LAS file: the signature is " +
                          quote_token(bytes.substr(0, las::signature.size())) + ", not 'LASF'");
  }
  if (bytes.size() < smallest_header) {
    throw_input_error(file, 0,
                      "truncated header: the file has " + std::to_string(bytes.size()) +
                          " bytes, a LAS header at least " + std::to_string(smallest_header));
  }
  const unsigned major = load<std::uint8_t>(bytes, las::version_major_at);
  const unsigned minor = load<std::uint8_t>(bytes, las::version_minor_at);
  if (major != 1 || minor > las::newest_minor_version) {
    throw_input_error(file, 0,
                      "unsupported LAS version " + version_text(major, minor) +
                          " (vcm reads 1.0 to 1.4)");
  }
  if (bytes.size() < las::header_size(minor)) {
    throw_input_error(file, 0,
                      "truncated header: the file has " + std::to_string(bytes.size()) +
                          " bytes, the LAS " + version_text(1, minor) + " header " +
                          std::to_string(las::header_size(minor)));
  }
  return minor;
}

/// Header Size and Offset to Point Data: the header fits the file and the points follow it.
void read_layout(const std::string& file, std::string_view bytes, LasHeader& header) {
  header.header_size = load<std::uint16_t>(bytes, las::header_size_at);
  const std::size_t standard_size = las::header_size(header.version_minor);
  if (header.header_size < standard_size) {
    throw_input_error(file, 0,
                      "header size " + std::to_string(header.header_size) +
                          " is smaller than the LAS " + version_text(1, header.version_minor) +
                          " header (" + std::to_string(standard_size) + " bytes)");
  }
  if (header.header_size > bytes.size()) {
    throw_input_error(file, 0,
                      "truncated header: header size " + std::to_string(header.header_size) +
                          ", the file has " + std::to_string(bytes.size()) + " bytes");
  }
  header.point_data_offset = load<std::uint32_t>(bytes, las::point_data_offset_at);
  if (header.point_data_offset < header.header_size) {
    throw_input_error(file, 0,
                      "offset to point data " + std::to_string(header.point_data_offset) +
                          " lies inside the header (" + std::to_string(header.header_size) +
                          " bytes)");
  }
  if (header.point_data_offset > bytes.size()) {
    throw_input_error(file, 0,
                      "offset to point data " + std::to_string(header.point_data_offset) +
                          " lies past the end of the file (" + std::to_string(bytes.size()) +
                          " bytes)");
  }
}

/// Point Data Record Format and Length: an uncompressed format 0-10, records holding its fields.
void read_record_format(const std::string& file, std::string_view bytes, LasHeader& header) {
  const unsigned format_byte = load<std::uint8_t>(bytes, las::point_format_at);
  if ((format_byte & las::compression_bits) != 0) {
    char hex[8];
    std::snprintf(hex, sizeof(hex), "0x%02X", format_byte);
    throw_laz_error(file, std::string("point data record format ") + hex +
                              " has the LASzip compression bit set: ");
  }
  if (format_byte > las::newest_point_format) {
    throw_input_error(file, 0,
                      "unsupported point data record format " + std::to_string(format_byte) +
                          " (LAS defines 0 to 10)");
  }
  header.point_format = format_byte;
  header.record_length = load<std::uint16_t>(bytes, las::record_length_at);
  const std::size_t base_size = las::record_base_size[format_byte];
  if (header.record_length < base_size) {
    throw_input_error(file, 0,
                      "point data record length " + std::to_string(header.record_length) +
                          " is smaller than the " + std::to_string(base_size) +
                          " bytes of point data record format " + std::to_string(format_byte));
  }
}

/// Scale factors and offsets: finite, and the scales non-zero, or no coordinate means anything.
void read_scales(const std::string& file, std::string_view bytes, LasHeader& header) {
  constexpr std::array<char, 3> axes{'X', 'Y', 'Z'};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    header.scale[axis] = load<double>(bytes, las::scale_at + 8 * axis);
    header.offset[axis] = load<double>(bytes, las::offset_at + 8 * axis);
    const std::string name(1, axes[axis]);
    if (!std::isfinite(header.scale[axis]) || header.scale[axis] == 0.0) {
      char text[40];
      std::snprintf(text, sizeof(text), "%g", header.scale[axis]);
      throw_input_error(file, 0, name + " scale factor is " + text + " (must be finite, not 0)");
    }
    if (!std::isfinite(header.offset[axis])) {
      throw_input_error(file, 0, name + " offset is not finite");
    }
  }
}

/// The number of point records: LAS 1.4's 64-bit field where it is set, else the legacy 32-bit
/// one (§2.4; §2.1: a writer keeping legacy compatibility sets both, and where a non-zero legacy
/// count differs from the 1.4 one the file is in error). Checked against the bytes after the
/// offset to point data.
void read_point_count(const std::string& file, std::string_view bytes, LasHeader& header) {
  const std::uint64_t legacy_count = load<std::uint32_t>(bytes, las::legacy_point_count_at);
  const std::uint64_t count_14 =
      header.version_minor >= 4 ? load<std::uint64_t>(bytes, las::point_count_at) : 0;
  if (legacy_count != 0 && count_14 != 0 && legacy_count != count_14) {
    throw_input_error(file, 0,
                      "the legacy point count " + std::to_string(legacy_count) +
                          " differs from the LAS 1.4 point count " + std::to_string(count_14) +
                          " (the header needs repair)");
  }
  header.point_count = count_14 != 0 ? count_14 : legacy_count;
  if (header.point_count == 0) throw_input_error(file, 0, "no points");
  const std::uint64_t records_held =
      (bytes.size() - header.point_data_offset) / header.record_length;
  if (header.point_count > records_held) {
    throw_input_error(file, 0,
                      "truncated point data: the header says " +
                          std::to_string(header.point_count) + " points of " +
                          std::to_string(header.record_length) + " bytes from byte " +
                          std::to_string(header.point_data_offset) + ", the file holds " +
                          std::to_string(records_held));
  }
}

}  // namespace

LasHeader read_las_header(const std::string& file, std::string_view bytes) {
  LasHeader header;
  header.version_minor = check_signature_and_version(file, bytes);
  read_layout(file, bytes, header);
  read_record_format(file, bytes, header);
  read_scales(file, bytes, header);
  read_point_count(file, bytes, header);
  return header;
}

namespace {

/// "dir/scan.laz" → "scan.las"; "dir/scan.las" → "scan_decompressed.las": the output of the
/// example commands (the file's name only, which keeps the message one short line).
std::string decompressed_name(const std::filesystem::path& input) {
  std::filesystem::path output = input.filename();
  std::string extension = output.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".las") return output.replace_extension().string() + "_decompressed.las";
  return output.replace_extension(".las").string();
}

}  // namespace

std::string las_point_text(std::uint64_t point, std::uint64_t count) {
  return "point " + std::to_string(point + 1) + " of " + std::to_string(count) + ": ";
}

void throw_laz_error(const std::string& file, const std::string& why) {
  const std::filesystem::path input(file);
  const std::string name = input.filename().string();
  const std::string output = decompressed_name(input);
  throw_input_error(file, 0,
                    why + "LAZ is compressed LAS, which vcm does not read: decompress it first, "
                          "e.g. laszip -i " + name + " -o " + output + " or pdal translate " +
                        name + " " + output);
}

std::array<double, 3> LasHeader::position(std::string_view bytes, std::uint64_t point) const {
  const std::size_t record = point_data_offset + point * record_length;
  std::array<double, 3> coordinates{};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    // X, Y, Z: int32 at the start of every record format (§2.6); the coordinate is
    // value × scale + offset (§2.4), in double precision.
    coordinates[axis] = static_cast<double>(load<std::int32_t>(bytes, record + 4 * axis)) * scale[axis] + offset[axis];
  }
  return coordinates;
}

PointCloud read_las(const std::string& file, std::string_view bytes) {
  const LasHeader header = read_las_header(file, bytes);
  // The count is at most the file's size over the record length (read_point_count).
  const auto count = static_cast<std::size_t>(header.point_count);
  PointCloudBuilder builder({"x", "y", "z"}, {0, 1, 2}, count);
  for (std::size_t point = 0; point < count; ++point) {
    const std::array<double, 3> coordinates = header.position(bytes, point);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      if (!std::isfinite(coordinates[axis])) check_coordinate(file, 0, las_point_text(point, count), coordinates[axis]);
      builder.set(point, axis, coordinates[axis]);
    }
  }
  return builder.finish(file, count);
}

}  // namespace vcm::detail
