// include/vcm/io/write_point_cloud.h — write per-point columns (positions, estimates) to a file.
//
// In: column names and a #P by C matrix of values. Out: a .ply, .csv, .pcd or .las file at path
// (the extension, any case, picks the format), written whole or not at all: the bytes go to a
// temporary file "path.tmp-XXXXXX" in the same folder, which is renamed onto path only once it
// is complete and closed; on any failure it is removed (conventions.md, "Files").
//   .ply  one "vertex" element, one property per column in order: "double" for a double column,
//         "int" (int32) for an integer column; binary_little_endian unless options.ascii, where
//         doubles are written as the shortest text that reads back to the same bits
//   .csv  a header row with the column names joined by ',', then one row per point; doubles as
//         shortest round-trip text, NaN as "nan", integer columns without decimals
//   .pcd  PCL's format, version 0.7, WIDTH #P, HEIGHT 1, one field per column in order;
//         DATA binary (little-endian) unless options.ascii (shortest round-trip text of the
//         double, or of the float widened to double for F 4; "nan").
//         Columns nx ny nz are written as PCL's normal_x normal_y normal_z, so that PCL and
//         Open3D read them as normals; the other names stay. x y z and the normals are TYPE F
//         SIZE 4 (float32, rounded to nearest): PCL's PointXYZ/PointNormal take only that, and
//         Open3D 0.16 reads binary F 8 positions and normals as zeros. Every other double column
//         is F 8 (exact), integer columns I 4. Write .ply or .csv for exact positions
//   .las  LAS 1.4, point data record format 6, one Extra Bytes VLR: x y z are the record's X Y Z,
//         quantized (one power-of-ten scale, a round offset near the box's centre per axis, each
//         coordinate within scale/2 ≈ 1.7e-9 of the extent at most); every other column is an
//         extra-bytes field of its name, double (data_type 10) or int32 (data_type 6) for an
//         integer column, exact. options.ascii does not apply
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vcm {

/// One output column.
struct OutputColumn {
  std::string name;      //!< PLY property / CSV header name, e.g. "nx" (conventions.md)
  bool integer = false;  //!< int32 in PLY, no decimals in CSV; values must be whole int32s
};

/// Options of write_point_cloud().
struct WriteOptions {
  bool ascii = false;  //!< PLY: "format ascii 1.0" instead of binary_little_endian; PCD: DATA ascii
};

/// Writes one row per point, columns in the given order.
///
/// @param[in] path     output file; extension .ply, .csv, .pcd or .las (any case)
/// @param[in] columns  C column descriptions; names non-empty, unique, without blanks or commas
/// @param[in] values   #P by C; integer columns must hold whole numbers in the int32 range
/// @param[in] options  PLY and PCD encoding
/// @throws vcm::OutputError "path: cannot write (reason)" when the folder is missing or not
///         writable, the disk is full, ...; or naming the path and the accepted extensions for
///         any other extension. No file at path is created or changed then, and no temporary
///         file is left.
/// @throws std::invalid_argument when values has not C columns, a name is invalid, or an
///         integer column holds a value that is not a whole int32 (NaN included), or (.pcd)
///         when two columns get the same field name (nx and normal_x), or (.las) when there is no
///         x, y or z column, an x y z is not finite, a name is longer than 32 bytes or there are
///         more than 341 other columns
void write_point_cloud(const std::string& path, const std::vector<OutputColumn>& columns,
                       const Eigen::Ref<const Eigen::MatrixXd>& values,
                       const WriteOptions& options = {});

/// Throws the vcm::OutputError of write_point_cloud() for a path whose extension it does not
/// write (before a long computation whose output would be refused).
void check_output_format(const std::string& path);

/// The smallest and largest x, y, z of the rows a .las output will hold.
struct XyzBounds {
  Eigen::Vector3d low, high;
};

/// write_point_cloud() a block of rows at a time, for outputs larger than memory: the header is
/// written first (the row count, and for .las the bounds of x y z, known before the rows), then
/// each block, then commit() renames the temporary file onto path. Without commit() (an error, an
/// interruption) the temporary file is removed and path is left as it was. The bytes are
/// write_point_cloud()'s for the same rows.
///
///   vcm::PointCloudWriter out("big.ply", columns, row_count);
///   for (...) out.write(block);  // #rows by C
///   out.commit();
class PointCloudWriter {
 public:
  /// @param[in] xyz_bounds  required for .las (its grid is chosen from them), ignored otherwise
  /// @throws as write_point_cloud() does for the path and the columns; std::invalid_argument for
  ///         a .las output without xyz_bounds
  PointCloudWriter(const std::string& path, const std::vector<OutputColumn>& columns, std::uint64_t row_count,
                   const WriteOptions& options = {}, const std::optional<XyzBounds>& xyz_bounds = std::nullopt);
  PointCloudWriter(const PointCloudWriter&) = delete;
  PointCloudWriter& operator=(const PointCloudWriter&) = delete;
  ~PointCloudWriter();

  /// Appends rows. @throws as write_point_cloud() does for the values (rows numbered from the
  /// first row of the file), std::invalid_argument beyond row_count rows or, for .las, for an
  /// x y z outside xyz_bounds; vcm::OutputError when the file cannot be written
  void write(const Eigen::Ref<const Eigen::MatrixXd>& values);

  /// Closes and renames the file. @throws std::invalid_argument unless row_count rows were
  /// written; vcm::OutputError
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace vcm
