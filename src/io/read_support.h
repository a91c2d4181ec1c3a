// src/io/read_support.h — internal helpers shared by the point-cloud readers (not installed).
//
// Every reader turns a file's bytes into a ParsedTable (all per-point columns, row-major), and
// make_point_cloud() splits that into positions and extras. Errors are vcm::InputError with one
// line, "file:line: what" (or "file: what" where no line applies).
#pragma once

#include "vcm/io/point_cloud.h"

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// All columns that a reader found, before x y z are split from the extras.
struct ParsedTable {
  std::vector<std::string> column_names;  //!< every per-point column, file order
  std::array<std::size_t, 3> xyz_columns{0, 1, 2};  //!< indices of x, y, z in column_names
  std::vector<double> values;  //!< row-major, #rows by column_names.size()
};

/// Throws InputError "file:line: what", or "file: what" when line is 0.
/// @param[in] file  the path as the user gave it
/// @param[in] line  1-based line number, 0 for none
/// @param[in] what  the problem, without a trailing period
[[noreturn]] void throw_input_error(const std::string& file, std::size_t line,
                                    const std::string& what);

/// The whole file as bytes, read in one go.
/// @param[in] path  file to read
/// @throws InputError "path: cannot open file (reason)", "path: is a directory", read errors
[[nodiscard]] std::string load_file(const std::string& path);

/// Parses exactly one number (std::from_chars, plus an optional leading '+'; "nan", "inf" and
/// out-of-range magnitudes, which become ±inf or 0, are accepted).
/// @param[in]  token  the characters of the number, no surrounding whitespace
/// @param[out] value  the number when true is returned, untouched otherwise
/// @return false when token is not entirely one number
[[nodiscard]] bool parse_double(std::string_view token, double& value);

/// token in single quotes for a message, cut to 40 characters ("'abc'", "'aaaa…'").
[[nodiscard]] std::string quote_token(std::string_view token);

/// Throws InputError "file:line: coordinate is not finite (nan)" unless value is finite.
/// @param[in] file   the path for the message
/// @param[in] line   1-based line, 0 for none
/// @param[in] where  prefix placed before the text when not empty ("vertex 17: ")
/// @param[in] value  the coordinate to check
void check_coordinate(const std::string& file, std::size_t line, const std::string& where,
                      double value);

/// True for the whitespace that separates tokens within a line: space, \t, \r, \v, \f.
[[nodiscard]] inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Takes the next blank-separated token off the front of rest.
/// @param[in,out] rest   the unread part of a line; on return, what follows the token
/// @param[out]    token  the token when true is returned
/// @return false when rest holds only blanks
[[nodiscard]] inline bool next_token(std::string_view& rest, std::string_view& token) {
  std::size_t begin = 0;
  while (begin < rest.size() && is_blank(rest[begin])) ++begin;
  if (begin == rest.size()) {
    rest = {};
    return false;
  }
  std::size_t end = begin;
  while (end < rest.size() && !is_blank(rest[end])) ++end;
  token = rest.substr(begin, end - begin);
  rest.remove_prefix(end);
  return true;
}

/// text without its leading and trailing blanks.
[[nodiscard]] std::string_view trim_blanks(std::string_view text);

/// Hands out the lines of a text one by one, without the '\n' and without a trailing '\r'.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  /// @param[out] line  the next line
  /// @return false at the end of the text
  [[nodiscard]] bool next(std::string_view& line);

  /// 1-based number of the line last returned by next() (0 before the first call).
  [[nodiscard]] std::size_t line_number() const { return line_number_; }

  /// Byte offset, in text, of the first character not yet returned.
  [[nodiscard]] std::size_t offset() const { return offset_; }

 private:
  std::string_view text_;
  std::size_t offset_ = 0;
  std::size_t line_number_ = 0;
};

/// Splits a table into a PointCloud: x y z into positions, every other column into the extras,
/// in file order.
/// @param[in] file   the path, for messages
/// @param[in] table  columns and row-major values
/// @throws InputError "file: no points" or "file: 3 points, at least 4 are needed"
[[nodiscard]] PointCloud make_point_cloud(const std::string& file, const ParsedTable& table);

}  // namespace vcm::detail
