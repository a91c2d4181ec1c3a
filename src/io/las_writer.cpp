// src/io/las_writer.cpp — LAS 1.4 header, Extra Bytes VLR and Point Data Record Format 6 records
// for write_point_cloud() (las_writer.h), from the ASPRS LAS 1.4 R15 specification (the
// offsets: las_format.h).
#include "io/las_writer.h"

#include "io/las_format.h"
#include "io/write_support.h"
#include "vcm/version.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace vcm::detail {
namespace {

constexpr std::size_t max_extra_fields = 65535 / las::extra_bytes_descriptor_size;  // 341
/// The largest record value used: one below INT32_MAX, so that rounding at the edge stays inside.
constexpr double largest_record = std::numeric_limits<std::int32_t>::max() - 1.0;
constexpr int lowest_exponent = -307;  // 1e-307: below it the scale would be subnormal

/// The double nearest 10^exponent (exact for 0 <= exponent <= 22, correctly rounded for
/// -22 <= exponent < 0), so that the header shows 0.001, not 0.0010000000000000002.
double power_of_ten(int exponent) {
  if (exponent < 0 && exponent >= -22) return 1.0 / power_of_ten(-exponent);
  if (exponent >= 0 && exponent <= 22) {
    double power = 1.0;
    for (int i = 0; i < exponent; ++i) power *= 10.0;
    return power;
  }
  return std::pow(10.0, exponent);
}

/// value rounded to a multiple of 10^exponent (in decimal: a round number), or value itself where
/// that multiple is beyond what a double tells apart.
double round_to_power_of_ten(double value, int exponent) {
  constexpr double exact_integers = 0x1p52;
  if (exponent < 0 && exponent >= -22) {
    const double inverse = power_of_ten(-exponent);
    const double units = value * inverse;
    return std::fabs(units) < exact_integers ? std::nearbyint(units) / inverse : value;
  }
  const double step = power_of_ten(exponent);
  const double units = value / step;
  return std::fabs(units) < exact_integers ? std::nearbyint(units) * step : value;
}

}  // namespace

void coordinate_bounds(const LasLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& values,
                       std::array<double, 3>& low, std::array<double, 3>& high) {
  constexpr std::array<const char*, 3> names{"x", "y", "z"};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto column = values.col(layout.xyz[axis]);
    if (!column.allFinite()) {
      throw std::invalid_argument(std::string("write_point_cloud: a .las file needs finite "
                                              "coordinates, column '") +
                                  names[axis] + "' holds NaN or infinity");
    }
    low[axis] = column.minCoeff();
    high[axis] = column.maxCoeff();
  }
}

namespace {

/// Quantizes every coordinate on the grid; false when one falls outside the int32 range.
bool quantize_all(const LasLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& values,
                  LasGrid& grid) {
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto column = values.col(layout.xyz[axis]);
    // The extreme records come from the extreme coordinates: rounding is monotonic.
    const double low = std::nearbyint((column.minCoeff() - grid.offset[axis]) / grid.scale);
    const double high = std::nearbyint((column.maxCoeff() - grid.offset[axis]) / grid.scale);
    if (!(low >= -largest_record && high <= largest_record)) return false;
    grid.min_record[axis] = static_cast<std::int32_t>(low);
    grid.max_record[axis] = static_cast<std::int32_t>(high);
  }
  return true;
}

template <class Scalar>
void put(std::string& bytes, std::size_t at, Scalar value) {
  store_little_endian(bytes.data() + at, value);
}

/// Copies text into a char[size] field, the unused bytes left zero (§2.4, §4.3).
void put_text(std::string& bytes, std::size_t at, std::string_view text, std::size_t size) {
  bytes.replace(at, std::min(text.size(), size), text.substr(0, size));
}

/// The Extra Bytes VLR (§2.5 header, §4.3 payload): one descriptor per extra field, data_type
/// 10 (double) or 6 (int32), options 0 (no no_data, min, max, scale or offset: the values are
/// the numbers themselves), unused fields zero. None ("") without extra fields.
std::string extra_bytes_vlr(const LasLayout& layout) {
  if (layout.extras.empty()) return {};
  const std::size_t payload = layout.extras.size() * las::extra_bytes_descriptor_size;
  std::string vlr(las::vlr_header_size + payload, '\0');
  put_text(vlr, las::vlr_user_id_at, las::extra_bytes_user_id, 16);
  put(vlr, las::vlr_record_id_at, las::extra_bytes_record_id);
  put(vlr, las::vlr_length_at, static_cast<std::uint16_t>(payload));
  put_text(vlr, las::vlr_description_at, "vcm output fields", 32);
  std::size_t at = las::vlr_header_size;
  for (const LasExtraField& field : layout.extras) {
    vlr[at + las::extra_bytes_data_type_at] =
        static_cast<char>(field.integer ? las::extra_bytes_int32 : las::extra_bytes_double);
    put_text(vlr, at + las::extra_bytes_name_at, field.name, las::extra_bytes_name_size);
    at += las::extra_bytes_descriptor_size;
  }
  return vlr;
}

}  // namespace

LasLayout las_layout(const std::vector<OutputColumn>& columns) {
  LasLayout layout;
  constexpr std::array<std::string_view, 3> axis_names{"x", "y", "z"};
  std::array<bool, 3> found{false, false, false};
  layout.record_length = las::record_base_size[las::written_point_format];
  for (std::size_t column = 0; column < columns.size(); ++column) {
    const std::string& name = columns[column].name;
    const auto index = static_cast<Eigen::Index>(column);
    const auto axis = std::find(axis_names.begin(), axis_names.end(), name);
    if (axis != axis_names.end()) {
      const auto axis_index = static_cast<std::size_t>(axis - axis_names.begin());
      found[axis_index] = true;
      layout.xyz[axis_index] = index;
      continue;
    }
    if (name.size() > las::extra_bytes_name_size) {
      throw std::invalid_argument("write_point_cloud: column name '" + name +
                                  "' is longer than the 32 bytes of a LAS Extra Bytes name");
    }
    layout.extras.push_back({name, index, columns[column].integer});
    layout.record_length += columns[column].integer ? 4 : 8;
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis]) {
      throw std::invalid_argument("write_point_cloud: a .las file needs the columns x, y and z, "
                                  "there is no '" + std::string(axis_names[axis]) +
                                  "' (write .ply or .csv)");
    }
  }
  if (layout.extras.size() > max_extra_fields) {
    throw std::invalid_argument("write_point_cloud: " + std::to_string(layout.extras.size()) +
                                " columns besides x y z, a LAS Extra Bytes VLR describes at most " +
                                std::to_string(max_extra_fields));
  }
  return layout;
}

LasGrid las_grid(const LasLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& values) {
  LasGrid grid;
  if (values.rows() == 0) return grid;
  std::array<double, 3> low{};
  std::array<double, 3> high{};
  coordinate_bounds(layout, values, low, high);
  // Halves, so that nothing overflows even for coordinates near ±DBL_MAX.
  double half_extent = 0.0;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    half_extent = std::max(half_extent, high[axis] / 2 - low[axis] / 2);
  }
  if (half_extent == 0.0) {
    // One point, repeated: the offsets are its coordinates, every record value 0, exact.
    grid.scale = 1.0;
    for (std::size_t axis = 0; axis < 3; ++axis) grid.offset[axis] = low[axis];
    return grid;
  }
  // Offsets: the centre rounded to a multiple of the largest power of ten <= half_extent, which
  // moves it by at most half_extent / 2 per axis; on an axis where every point has the same
  // coordinate (a flat cloud), that coordinate, so that it stays exact.
  const int rounding_exponent =
      std::max(lowest_exponent, static_cast<int>(std::floor(std::log10(half_extent))));
  double half_reach = 0.0;  // half the largest distance of a coordinate from its offset
  for (std::size_t axis = 0; axis < 3; ++axis) {
    grid.offset[axis] = low[axis] == high[axis]
                            ? low[axis]
                            : round_to_power_of_ten(low[axis] / 2 + high[axis] / 2,
                                                    rounding_exponent);
    half_reach = std::max({half_reach, high[axis] / 2 - grid.offset[axis] / 2,
                           grid.offset[axis] / 2 - low[axis] / 2});
  }
  // Scale: the smallest power of ten that keeps the farthest coordinate within the int32 range;
  // one power up where rounding pushed a record past it.
  int exponent = std::max(
      lowest_exponent, static_cast<int>(std::ceil(std::log10(half_reach / largest_record * 2))));
  for (int attempt = 0; attempt < 3; ++attempt, ++exponent) {
    grid.scale = power_of_ten(exponent);
    if (quantize_all(layout, values, grid)) return grid;
  }
  throw std::invalid_argument(
      "write_point_cloud: the coordinates span too wide a range for a LAS file's int32 grid");
}

std::string las_header(const LasLayout& layout, const LasGrid& grid, Eigen::Index row_count) {
  const std::string vlr = extra_bytes_vlr(layout);
  const std::size_t header_size = las::header_size(las::newest_minor_version);
  std::string header(header_size, '\0');
  header.replace(0, las::signature.size(), las::signature);
  // File Source ID, GUID: 0 (not assigned). Global Encoding: WKT (§2.2: the CRS of point
  // formats 6-10 is WKT; there is none here, so no WKT VLR either).
  put(header, las::global_encoding_at, las::global_encoding_wkt);
  header[las::version_major_at] = 1;
  header[las::version_minor_at] = static_cast<char>(las::newest_minor_version);
  // System Identifier (§2.4, table "System Identifier"): "OTHER" for data made by processing.
  put_text(header, las::system_identifier_at, "OTHER", 32);
  put_text(header, las::generating_software_at, "vcm " + version(), 32);
  const auto today = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day date(today);
  const std::chrono::sys_days new_year(date.year() / std::chrono::January / 1);
  put(header, las::creation_day_at, static_cast<std::uint16_t>((today - new_year).count() + 1));
  put(header, las::creation_year_at, static_cast<std::uint16_t>(static_cast<int>(date.year())));
  put(header, las::header_size_at, static_cast<std::uint16_t>(header_size));
  put(header, las::point_data_offset_at, static_cast<std::uint32_t>(header_size + vlr.size()));
  put(header, las::vlr_count_at, static_cast<std::uint32_t>(vlr.empty() ? 0 : 1));
  header[las::point_format_at] = static_cast<char>(las::written_point_format);
  put(header, las::record_length_at, static_cast<std::uint16_t>(layout.record_length));
  // Legacy Number of Point Records and by Return stay 0: a file of point format 6 keeps no legacy
  // compatibility (§2.1, §2.4).
  for (std::size_t axis = 0; axis < 3; ++axis) {
    put(header, las::scale_at + 8 * axis, grid.scale);
    put(header, las::offset_at + 8 * axis, grid.offset[axis]);
    // Max and Min: the extents of the coordinates as a reader decodes them.
    put(header, las::bounds_at + 16 * axis, grid.max_record[axis] * grid.scale + grid.offset[axis]);
    put(header, las::bounds_at + 16 * axis + 8,
        grid.min_record[axis] * grid.scale + grid.offset[axis]);
  }
  // No waveform data, no EVLR (their starts and count stay 0). Every point is return 1 of 1.
  put(header, las::point_count_at, static_cast<std::uint64_t>(row_count));
  put(header, las::by_return_at, static_cast<std::uint64_t>(row_count));
  return header + vlr;
}

char* format_las_record(const LasLayout& layout, const LasGrid& grid,
                        const Eigen::Ref<const Eigen::MatrixXd>& values, Eigen::Index row,
                        char* destination) {
  const std::size_t base_size = las::record_base_size[las::written_point_format];
  std::fill_n(destination, base_size, '\0');
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const double coordinate = values(row, layout.xyz[axis]);
    const double record = std::nearbyint((coordinate - grid.offset[axis]) / grid.scale);
    store_little_endian(destination + 4 * axis, static_cast<std::int32_t>(record));
  }
  // Intensity, classification, scan angle, user data, point source ID and GPS time stay 0
  // (§2.6: unused attributes are zero); return number 1 of 1.
  destination[las::returns_at] = static_cast<char>(las::single_return);
  char* position = destination + base_size;
  for (const LasExtraField& field : layout.extras) {
    const double value = values(row, field.column);
    position = field.integer ? store_little_endian(position, static_cast<std::int32_t>(value))
                             : store_little_endian(position, value);
  }
  return position;
}

}  // namespace vcm::detail
