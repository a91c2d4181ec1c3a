// src/io/las_writer.h — internal: the LAS header and point records of write_point_cloud() (not
// installed).
//
// In: the output columns, x y z among them. Out: a LAS 1.4 header with one Extra Bytes VLR, and
// each row as a Point Data Record Format 6 record (30 bytes) followed by its extra bytes: every
// column other than x y z, in column order, as a double (data_type 10) or, for an integer column,
// an int32 (data_type 6), named as the column, so that CloudCompare, PDAL and LAStools show them
// as scalar fields; write_point_cloud.cpp puts them in its temporary file.
//
// LAS stores positions as int32 record values with a scale and offset per axis (§2.4), so x y z
// are quantized: one scale for the three axes, the smallest power of ten with which every point
// lies within the int32 range around an offset that is a round number near the bounding box's
// centre; each coordinate then reads back within scale / 2 (plus the rounding of a double) of
// the value written. scale / 2 is about 3.75 × 2^-31 ≈ 1.7e-9 of the box's largest extent at
// most (for boxes wider than ~1e-297): the finest int32 grid, made up to 10 times coarser by the
// power of ten and 1.5 times by the round offset. An axis on which all points agree (a flat
// cloud) takes that coordinate as its offset and stays exact. The extra bytes are the doubles
// and int32s themselves, exact.
#pragma once

#include "vcm/io/write_point_cloud.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vcm::detail {

/// One column stored as extra bytes after the Point Data Record Format 6 fields.
struct LasExtraField {
  std::string name;          //!< the column's name, at most 32 bytes (the descriptor's name field)
  Eigen::Index column = 0;   //!< where it is in the values
  bool integer = false;      //!< int32 (data_type 6) instead of double (data_type 10)
};

/// Where x y z and the other columns go in a record.
struct LasLayout {
  std::array<Eigen::Index, 3> xyz{};  //!< the columns named x, y, z
  std::vector<LasExtraField> extras;  //!< every other column, in order
  std::size_t record_length = 0;      //!< 30 + 8 per double + 4 per integer column
};

/// The record layout of the columns.
/// @throws std::invalid_argument when x, y or z is missing, a name is longer than 32 bytes, or
///         there are more extra columns than one Extra Bytes VLR describes (341)
[[nodiscard]] LasLayout las_layout(const std::vector<OutputColumn>& columns);

/// The quantization of x y z: record value = round((coordinate - offset) / scale).
struct LasGrid {
  double scale = 0.001;                   //!< the same power of ten for X, Y and Z
  std::array<double, 3> offset{};         //!< per axis, a round number near the box's centre
  std::array<std::int32_t, 3> min_record{};  //!< the smallest record value per axis
  std::array<std::int32_t, 3> max_record{};  //!< the largest record value per axis
};

/// Chooses the scale and offsets for these rows (see the top of this file).
/// @param[in] layout  from las_layout()
/// @param[in] values  #P by C
/// @throws std::invalid_argument when an x, y or z is not finite, or the box is too wide for any
///         int32 grid (a span beyond about 1e308)
[[nodiscard]] LasGrid las_grid(const LasLayout& layout,
                               const Eigen::Ref<const Eigen::MatrixXd>& values);

/// Per axis, the smallest and largest coordinate of the rows.
/// @throws std::invalid_argument naming the column if one is not finite
void coordinate_bounds(const LasLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& values,
                       std::array<double, 3>& low, std::array<double, 3>& high);

/// The Public Header Block (375 bytes) and the Extra Bytes VLR, up to the first point record.
/// The bounds are those of the quantized points, as a reader computes them; the creation date is
/// today's (UTC); the generating software "vcm <version>".
/// @param[in] layout     from las_layout()
/// @param[in] grid       from las_grid()
/// @param[in] row_count  number of point records
[[nodiscard]] std::string las_header(const LasLayout& layout, const LasGrid& grid,
                                     Eigen::Index row_count);

/// Writes one point record of layout.record_length bytes.
/// @param[in] layout       from las_layout()
/// @param[in] grid         from las_grid() on the same values
/// @param[in] values       #P by C
/// @param[in] row          the row to write
/// @param[out] destination room for layout.record_length bytes
/// @return the end of what was written
char* format_las_record(const LasLayout& layout, const LasGrid& grid,
                        const Eigen::Ref<const Eigen::MatrixXd>& values, Eigen::Index row,
                        char* destination);

}  // namespace vcm::detail
