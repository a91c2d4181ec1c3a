// src/io/pcd_writer.cpp — PCD header and row formatting for write_point_cloud() (pcd_writer.h).
#include "io/pcd_writer.h"

#include "io/write_support.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace vcm::detail {
namespace {

/// The fields that PCL's point types and Open3D store as float32.
constexpr std::array<std::string_view, 6> float_fields{"x",        "y",        "z",
                                                       "normal_x", "normal_y", "normal_z"};

/// value rounded to the nearest float (ties to even), ±inf beyond the float range (a double →
/// float conversion out of range is undefined behaviour in C++).
float round_to_float(double value) {
  constexpr double halfway_past_float_max = 0x1.ffffffp127;  // FLT_MAX + half its ulp
  if (std::fabs(value) >= halfway_past_float_max) {
    return value > 0 ? std::numeric_limits<float>::infinity()
                     : -std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(value);
}

}  // namespace

std::vector<PcdColumn> pcd_columns(const std::vector<OutputColumn>& columns) {
  constexpr std::array<std::string_view, 3> vcm_normals{"nx", "ny", "nz"};
  constexpr std::array<std::string_view, 3> pcl_normals{"normal_x", "normal_y", "normal_z"};
  std::vector<PcdColumn> fields;
  for (const OutputColumn& column : columns) {
    PcdColumn field;
    field.name = column.name;
    const auto normal = std::find(vcm_normals.begin(), vcm_normals.end(), column.name);
    if (normal != vcm_normals.end()) field.name = pcl_normals[normal - vcm_normals.begin()];
    for (const PcdColumn& other : fields) {
      if (other.name == field.name) {
        throw std::invalid_argument(
            "write_point_cloud: two columns are written as the PCD field '" + field.name + "'");
      }
    }
    if (column.integer) {
      field.type = 'I';
      field.size = 4;
    } else {
      const bool is_float =
          std::find(float_fields.begin(), float_fields.end(), field.name) != float_fields.end();
      field.size = is_float ? 4 : 8;
    }
    fields.push_back(std::move(field));
  }
  return fields;
}

std::string pcd_header(const std::vector<PcdColumn>& fields, Eigen::Index row_count, bool ascii) {
  std::string names;
  std::string sizes;
  std::string types;
  std::string counts;
  for (const PcdColumn& field : fields) {
    // append(), not " " + ...: that trips GCC 12's -Wrestrict
    names.append(" ").append(field.name);
    sizes.append(" ").append(std::to_string(field.size));
    types.append(" ").push_back(field.type);
    counts.append(" 1");
  }
  const std::string points = std::to_string(row_count);
  return "# .PCD v0.7 - Point Cloud Data file format, written by vcm\nVERSION 0.7\nFIELDS" + names +
         "\nSIZE" + sizes + "\nTYPE" + types + "\nCOUNT" + counts + "\nWIDTH " + points +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " +
         (ascii ? "ascii" : "binary") + "\n";
}

std::size_t pcd_row_bytes(const std::vector<PcdColumn>& fields, bool ascii) {
  constexpr std::size_t max_value_chars = 32;  // "-2.2250738585072014e-308" is 24
  if (ascii) return (max_value_chars + 1) * fields.size() + 1;
  std::size_t bytes = 0;
  for (const PcdColumn& field : fields) bytes += static_cast<std::size_t>(field.size);
  return bytes;
}

char* format_pcd_row(const std::vector<PcdColumn>& fields,
                     const Eigen::Ref<const Eigen::MatrixXd>& values, Eigen::Index row, bool ascii,
                     char* destination) {
  constexpr std::size_t max_value_chars = 32;
  for (std::size_t column = 0; column < fields.size(); ++column) {
    const PcdColumn& field = fields[column];
    const double value = values(row, static_cast<Eigen::Index>(column));
    if (!ascii) {
      if (field.type == 'I') {
        destination = store_little_endian(destination, static_cast<std::int32_t>(value));
      } else if (field.size == 4) {
        destination = store_little_endian(destination, round_to_float(value));
      } else {
        destination = store_little_endian(destination, value);
      }
      continue;
    }
    if (column > 0) *destination++ = ' ';
    char* const end = destination + max_value_chars;
    if (field.type == 'I') {
      destination = std::to_chars(destination, end, static_cast<std::int32_t>(value)).ptr;
    } else if (field.size == 4) {
      // The float's own value as the shortest double text ("0.9868422746658325", not
      // "0.98684227"): readers that parse F 4 text as float (PCL) and those that parse it as
      // double (Open3D) then both get the float that binary would hold.
      destination = format_number(destination, end, static_cast<double>(round_to_float(value)));
    } else {
      destination = format_number(destination, end, value);
    }
  }
  if (ascii) *destination++ = '\n';
  return destination;
}

}  // namespace vcm::detail
