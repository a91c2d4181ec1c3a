// src/io/pcd_writer.h — internal: the PCD header and rows of write_point_cloud() (not installed).
//
// In: the output columns. Out: a PCD 0.7 header (one unorganized cloud: HEIGHT 1) and each row
// as PCD ASCII text or little-endian binary; write_point_cloud.cpp puts them in its temporary
// file. Columns nx ny nz get PCL's names normal_x normal_y normal_z. x y z and the normals are
// TYPE F SIZE 4 (float32): PCL's PointXYZ / PointNormal and Open3D 0.16 read them only so (Open3D
// reads binary F 8 positions and normals as zeros). Every other double column is F 8, exact;
// integer columns are I 4.
#pragma once

#include "vcm/io/write_point_cloud.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace vcm::detail {

/// How one output column is stored in a PCD file.
struct PcdColumn {
  std::string name;  //!< the PCD field name (nx → normal_x, ...)
  char type = 'F';   //!< 'F' or 'I'
  int size = 8;      //!< bytes: F 4 or F 8, I 4
};

/// The PCD fields of the output columns, in order.
/// @throws std::invalid_argument when two columns get the same field name (nx and normal_x)
[[nodiscard]] std::vector<PcdColumn> pcd_columns(const std::vector<OutputColumn>& columns);

/// The header, up to and including the DATA line.
/// @param[in] fields     from pcd_columns()
/// @param[in] row_count  points (WIDTH and POINTS; HEIGHT is 1)
/// @param[in] ascii      DATA ascii instead of DATA binary
[[nodiscard]] std::string pcd_header(const std::vector<PcdColumn>& fields, Eigen::Index row_count,
                                     bool ascii);

/// The most bytes format_pcd_row() writes for one row.
[[nodiscard]] std::size_t pcd_row_bytes(const std::vector<PcdColumn>& fields, bool ascii);

/// Writes one row: binary little-endian values, or ASCII values separated by ' ' and ended by
/// '\n': the shortest text that reads back to the same double, for F 4 that of the float widened
/// to double (exact whether a reader parses it as float or as double), NaN as "nan".
/// @param[in] fields       from pcd_columns()
/// @param[in] values       #P by fields.size()
/// @param[in] row          the row to write
/// @param[in] ascii        text instead of binary
/// @param[out] destination room for pcd_row_bytes() bytes
/// @return the end of what was written
char* format_pcd_row(const std::vector<PcdColumn>& fields,
                     const Eigen::Ref<const Eigen::MatrixXd>& values, Eigen::Index row, bool ascii,
                     char* destination);

}  // namespace vcm::detail
