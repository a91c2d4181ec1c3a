// src/io/text_rows.h — internal: the rows of the XYZ and CSV formats, one line at a time, checked
// as read_point_cloud() documents, for the reader of a whole file (read_point_cloud.cpp) and the
// reader in chunks (read_point_chunks.cpp), which see the same messages.
#pragma once

#include "io/read_support.h"

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// The data lines of an XYZ file: "x y z" or "x y z nx ny nz", the same count on every line.
class XyzRows {
 public:
  explicit XyzRows(std::string file) : file_(std::move(file)) {}

  /// Parses one line.
  /// @param[in]  line         the line, without its '\n'
  /// @param[in]  line_number  1-based, for messages
  /// @param[out] values       the numbers of a data line, columns() of them
  /// @return false for a blank or '#' line
  /// @throws InputError "file:17: expected 3 or 6 numbers, got 2", "file:5: non-numeric token
  ///         'abc'", "file:9: expected 3 numbers as on line 1, got 6", "file:9: coordinate is not
  ///         finite (nan)"
  bool parse(std::string_view line, std::size_t line_number, std::array<double, 6>& values);

  /// 3 or 6 once a data line was parsed, 0 before.
  [[nodiscard]] std::size_t columns() const { return columns_; }

 private:
  std::string file_;
  std::size_t columns_ = 0;
  std::size_t first_data_line_ = 0;
};

/// The columns that a CSV header names.
struct CsvColumns {
  std::vector<std::string> names;     //!< as stored: x y z lower case, the others as written
  std::array<std::size_t, 3> xyz{};   //!< where x, y, z are among names
};

/// Reads the header row: blank lines before it are skipped. `lines` is left on the first row.
/// @throws InputError "file: no points", "file:1: header has no 'z' column (...)", "file:1:
///         duplicate column 'x'", "file:1: empty column name in the header"
[[nodiscard]] CsvColumns read_csv_header(const std::string& file, LineReader& lines);

/// The text after a UTF-8 byte order mark, if the text starts with one.
[[nodiscard]] std::string_view skip_byte_order_mark(std::string_view text);

/// Parses one row of a CSV file.
/// @param[out] values  one number per column, in header order
/// @param      fields  scratch space
/// @return false for a blank line
/// @throws InputError "file:5: expected 4 fields, got 3", "file:5: empty field in column 'y'",
///         "file:5: non-numeric token 'abc'", "file:5: coordinate is not finite (inf)"
bool parse_csv_row(const std::string& file, const CsvColumns& columns, std::string_view line, std::size_t line_number,
                   std::vector<double>& values, std::vector<std::string_view>& fields);

}  // namespace vcm::detail
