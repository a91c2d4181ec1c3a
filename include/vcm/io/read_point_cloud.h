// include/vcm/io/read_point_cloud.h — read a point cloud file into positions plus extra properties.
//
// In: a path whose extension (case-insensitive) picks the format. Out: a vcm::PointCloud with the
// x y z of every point, in file order, and every other per-point value as a named extra column.
// Formats (conventions.md, "Files"):
//   .ply        ascii, binary_little_endian, binary_big_endian; vertex properties of any PLY
//               scalar type (char/int8 ... double/float64); x y z required; other scalar vertex
//               properties become extras; list properties and other elements (faces) are skipped
//   .xyz .txt   whitespace-separated, 3 or 6 numbers per line, the same on every line; the last 3
//               of 6 become extras nx ny nz; blank lines and lines starting with '#' are skipped
//   .csv        a header row names the columns, x y z required (any case), the others become
//               extras under their header names; comma-separated, spaces around fields allowed
//   .off        "OFF" header ("COFF", "NOFF", "CNOFF" tolerated), counts line, vertices; faces are
//               ignored; '#' starts a comment; with NOFF/CNOFF the normals become nx ny nz extras
//   .pcd        PCL's format (header 0.7: VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT VIEWPOINT
//               POINTS DATA, '#' comments), DATA ascii, binary (little-endian) or
//               binary_compressed (LZF); fields of TYPE I, U (SIZE 1, 2, 4, 8) or F (4, 8) and any
//               COUNT; x y z required (COUNT 1); normal_x normal_y normal_z become the extras
//               nx ny nz, every other field an extra under its name (COUNT k > 1: name_0 ...
//               name_{k-1}; a 4-byte "rgb"/"rgba" as its packed 0xAARRGGBB integer); "_" padding
//               is skipped; WIDTH x HEIGHT must equal POINTS; VIEWPOINT is not applied. Points
//               whose x, y or z is NaN (PCL's invalid points of organized clouds) are skipped and
//               counted on stderr ("[vcm] scan.pcd: skipped 120 of 307200 points whose x, y or z
//               is NaN"), so the rows are the valid points in file order; ±inf is an error
//   .las        ASPRS LAS 1.0-1.4, point data record formats 0-10, uncompressed: x y z = record
//               value × scale + offset (double); no extras (the other attributes are not read);
//               VLRs and extra bytes skipped; LAS 1.4's 64-bit point count where set. .laz, or a
//               format byte with LASzip's compression bit, is an InputError saying to decompress
//               it first (laszip, pdal translate)
#pragma once

#include "vcm/io/point_cloud.h"

#include <string>

namespace vcm {

/// Reads a point cloud, choosing the format by the file's extension.
///
/// @param[in] path  file to read; its extension is one of .ply .xyz .txt .csv .off .pcd .las (any
///                  case)
/// @return positions #P by 3 and extras #P by E, rows in file order, #P >= 4
/// @throws vcm::InputError with one line naming the file and, where one applies, the line:
///         "cloud.xyz:17: expected 3 or 6 numbers, got 2", "cloud.csv:5: non-numeric token 'abc'",
///         "cloud.xyz:9: coordinate is not finite (nan)", "cloud.ply:3: unknown property type
///         'float128'", "cloud.ply: truncated binary body: expected 1000 vertices, file ends
///         after 412", "missing.ply: cannot open file (No such file or directory)",
///         "dir: is a directory", "empty.xyz: no points", "cloud.xyz: 3 points, at least 4 are
///         needed", "scan.pcd:4: TYPE has 3 entries but FIELDS (line 3) names 4 fields",
///         "scan.pcd: truncated binary data: expected 1000 points of 12 bytes, the file ends
///         after 412", or an unknown extension (the message lists the accepted ones). Non-finite
///         coordinates are errors; non-finite extras are kept. A count in a header is checked
///         against the file's size before anything is allocated from it.
[[nodiscard]] PointCloud read_point_cloud(const std::string& path);

}  // namespace vcm
