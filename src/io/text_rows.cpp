// src/io/text_rows.cpp — the XYZ and CSV rows (text_rows.h).
#include "io/text_rows.h"

#include <algorithm>
#include <cctype>

namespace vcm::detail {
namespace {

std::string lower_case(std::string_view text) {
  std::string lowered(text);
  for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lowered;
}

/// Splits a CSV line at commas, each field without surrounding blanks.
void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (;;) {
    const std::size_t comma = line.find(',');
    fields.push_back(trim_blanks(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

bool XyzRows::parse(std::string_view line, std::size_t line_number, std::array<double, 6>& values) {
  std::string_view rest = line;
  std::string_view token;
  if (!next_token(rest, token) || token.front() == '#') return false;
  rest = line;
  std::size_t count = 0;
  while (next_token(rest, token)) {
    if (count < values.size() && !parse_double(token, values[count]))
      throw_input_error(file_, line_number, "non-numeric token " + quote_token(token));
    ++count;
  }
  if (count != 3 && count != 6) throw_input_error(file_, line_number, "expected 3 or 6 numbers, got " + std::to_string(count));
  if (columns_ == 0) {
    columns_ = count;
    first_data_line_ = line_number;
  }
  if (count != columns_)
    throw_input_error(file_, line_number,
                      "expected " + std::to_string(columns_) + " numbers as on line " + std::to_string(first_data_line_) +
                          ", got " + std::to_string(count));
  for (std::size_t axis = 0; axis < 3; ++axis) check_coordinate(file_, line_number, "", values[axis]);
  return true;
}

std::string_view skip_byte_order_mark(std::string_view text) {
  constexpr std::string_view byte_order_mark = "\xEF\xBB\xBF";
  if (text.substr(0, byte_order_mark.size()) == byte_order_mark) text.remove_prefix(byte_order_mark.size());
  return text;
}

CsvColumns read_csv_header(const std::string& file, LineReader& lines) {
  std::string_view line;
  while (lines.next(line) && trim_blanks(line).empty()) {
  }
  if (trim_blanks(line).empty()) throw_input_error(file, 0, "no points");
  const std::size_t header_line = lines.line_number();

  std::vector<std::string_view> fields;
  split_fields(line, fields);
  CsvColumns columns;
  std::array<bool, 3> found{false, false, false};
  constexpr std::array<std::string_view, 3> axis_names{"x", "y", "z"};
  for (std::string_view name : fields) {
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
    if (name.empty()) throw_input_error(file, header_line, "empty column name in the header");
    const std::string lowered = lower_case(name);
    const auto axis = std::find(axis_names.begin(), axis_names.end(), lowered);
    const std::string stored = axis != axis_names.end() ? lowered : std::string(name);
    if (std::find(columns.names.begin(), columns.names.end(), stored) != columns.names.end())
      throw_input_error(file, header_line, "duplicate column " + quote_token(name));
    if (axis != axis_names.end()) {
      const auto index = static_cast<std::size_t>(axis - axis_names.begin());
      found[index] = true;
      columns.xyz[index] = columns.names.size();
    }
    columns.names.push_back(stored);
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis])
      throw_input_error(file, header_line,
                        "header has no " + quote_token(axis_names[axis]) +
                            " column (the first line must name the columns, e.g. x,y,z)");
  }
  return columns;
}

bool parse_csv_row(const std::string& file, const CsvColumns& columns, std::string_view line, std::size_t line_number,
                   std::vector<double>& values, std::vector<std::string_view>& fields) {
  if (trim_blanks(line).empty()) return false;
  split_fields(line, fields);
  const std::size_t column_count = columns.names.size();
  if (fields.size() != column_count)
    throw_input_error(file, line_number,
                      "expected " + std::to_string(column_count) + " fields, got " + std::to_string(fields.size()));
  values.resize(column_count);
  for (std::size_t column = 0; column < column_count; ++column) {
    if (fields[column].empty())
      throw_input_error(file, line_number, "empty field in column " + quote_token(columns.names[column]));
    if (!parse_double(fields[column], values[column]))
      throw_input_error(file, line_number, "non-numeric token " + quote_token(fields[column]));
    if (column == columns.xyz[0] || column == columns.xyz[1] || column == columns.xyz[2])
      check_coordinate(file, line_number, "", values[column]);
  }
  return true;
}

}  // namespace vcm::detail
