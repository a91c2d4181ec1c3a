// src/io/read_point_cloud.cpp — format dispatch, and the text formats XYZ, CSV and OFF.
//
// Every reader gets the whole file in one buffer and parses numbers with std::from_chars; the
// PLY reader lives in ply_reader.cpp, the PCD reader in pcd_reader.cpp, the LAS reader in
// las_reader.cpp (.laz is refused here, by its extension). A first pass over the lines counts
// the rows, so that the cloud is allocated once, and a count in a header (OFF) is never trusted
// beyond that.
#include "vcm/io/read_point_cloud.h"

#include "io/las_reader.h"
#include "io/pcd_reader.h"
#include "io/ply_reader.h"
#include "io/read_support.h"
#include "io/text_rows.h"
#include "vcm/errors.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <system_error>

namespace vcm {
namespace {

using detail::check_coordinate;
using detail::LineReader;
using detail::next_token;
using detail::parse_double;
using detail::PointCloudBuilder;
using detail::quote_token;
using detail::throw_input_error;
using detail::trim_blanks;

constexpr const char* accepted_extensions = ".ply, .xyz, .txt, .csv, .off, .pcd, .las";

std::string lower_case(std::string_view text) {
  std::string lowered(text);
  for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lowered;
}

/// Whether an XYZ line holds data (not blank, not a '#' comment).
bool is_xyz_data(std::string_view line) {
  std::string_view first;
  return next_token(line, first) && first.front() != '#';
}

/// .xyz / .txt: "x y z" or "x y z nx ny nz" on every data line.
PointCloud read_xyz(const std::string& file, std::string_view text) {
  // First pass: count the data lines, and the numbers on the first one, to allocate once.
  std::size_t data_lines = 0;
  std::size_t first_count = 0;
  LineReader scan(text);
  std::string_view line;
  while (scan.next(line)) {
    if (!is_xyz_data(line)) continue;
    if (data_lines++ > 0) continue;
    std::string_view rest = line, token;
    while (next_token(rest, token)) ++first_count;
  }
  const std::size_t column_count = first_count == 6 ? 6 : 3;  // other counts fail below
  std::vector<std::string> names{"x", "y", "z"};
  if (column_count == 6) names.insert(names.end(), {"nx", "ny", "nz"});
  PointCloudBuilder builder(names, {0, 1, 2}, data_lines);

  LineReader lines(text);
  detail::XyzRows rows(file);
  std::size_t row = 0;
  std::array<double, 6> values{};
  while (lines.next(line)) {
    if (!rows.parse(line, lines.line_number(), values)) continue;
    for (std::size_t column = 0; column < rows.columns(); ++column) builder.set(row, column, values[column]);
    ++row;
  }
  return builder.finish(file, row);
}

/// .csv: a header row naming the columns, then one row of numbers per point.
PointCloud read_csv(const std::string& file, std::string_view text) {
  LineReader lines(detail::skip_byte_order_mark(text));
  const detail::CsvColumns columns = detail::read_csv_header(file, lines);
  // Every non-blank line after the header is a row: count them to allocate once.
  std::size_t row_capacity = 0;
  std::string_view line;
  for (LineReader scan = lines; scan.next(line);) row_capacity += !trim_blanks(line).empty();
  PointCloudBuilder builder(columns.names, columns.xyz, row_capacity);
  std::size_t row = 0;
  std::vector<double> values;
  std::vector<std::string_view> fields;
  while (lines.next(line)) {
    if (!detail::parse_csv_row(file, columns, line, lines.line_number(), values, fields)) continue;
    for (std::size_t column = 0; column < values.size(); ++column) builder.set(row, column, values[column]);
    ++row;
  }
  return builder.finish(file, row);
}

/// The next line of an OFF file with text in it, its '#' comment removed.
bool next_off_line(LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    line = trim_blanks(line.substr(0, line.find('#')));
    if (!line.empty()) return true;
  }
  return false;
}

/// Whether keyword is an OFF header that vcm reads: [ST][C][N]OFF. Sets has_normals for N.
bool is_off_keyword(std::string_view keyword, bool& has_normals) {
  if (keyword.substr(0, 2) == "ST") keyword.remove_prefix(2);
  if (keyword.substr(0, 1) == "C") keyword.remove_prefix(1);
  has_normals = keyword.substr(0, 1) == "N";
  if (has_normals) keyword.remove_prefix(1);
  return keyword == "OFF";
}

/// .off: "OFF", "V F E", then V vertex lines "x y z ..."; faces are not read.
PointCloud read_off(const std::string& file, std::string_view text) {
  LineReader lines(text);
  std::string_view line;
  std::string_view keyword;
  if (!next_off_line(lines, line)) throw_input_error(file, 0, "no points");
  std::string_view rest = line;
  bool has_normals = false;
  if (!next_token(rest, keyword) || !is_off_keyword(keyword, has_normals)) {
    throw_input_error(file, lines.line_number(),
                      "expected an 'OFF' header, got " + quote_token(line));
  }

  // The counts follow on the same line or on the next one.
  std::string_view count_token;
  if (!next_token(rest, count_token)) {
    if (!next_off_line(lines, line)) throw_input_error(file, 0, "no counts line after 'OFF'");
    rest = line;
    (void)next_token(rest, count_token);
  }
  std::uint64_t vertex_count = 0;
  const auto [end, error] =
      std::from_chars(count_token.data(), count_token.data() + count_token.size(), vertex_count);
  if (error != std::errc() || end != count_token.data() + count_token.size()) {
    throw_input_error(file, lines.line_number(),
                      "invalid vertex count " + quote_token(count_token));
  }

  const std::size_t needed = has_normals ? 6 : 3;
  std::vector<std::string> names{"x", "y", "z"};
  if (has_normals) names.insert(names.end(), {"nx", "ny", "nz"});
  // Each vertex takes a line: the lines left with text in them bound the rows to allocate.
  std::size_t lines_left = 0;
  for (LineReader scan = lines; next_off_line(scan, line);) ++lines_left;
  PointCloudBuilder builder(names, {0, 1, 2}, std::min<std::uint64_t>(vertex_count, lines_left));
  std::array<double, 6> values{};
  for (std::uint64_t vertex = 0; vertex < vertex_count; ++vertex) {
    if (!next_off_line(lines, line)) {
      throw_input_error(file, 0,
                        "expected " + std::to_string(vertex_count) + " vertices, file ends after " +
                            std::to_string(vertex));
    }
    rest = line;
    std::string_view token;
    std::size_t count = 0;
    while (count < needed && next_token(rest, token)) {
      if (!parse_double(token, values[count])) {
        throw_input_error(file, lines.line_number(), "non-numeric token " + quote_token(token));
      }
      ++count;
    }
    if (count < needed) {
      throw_input_error(file, lines.line_number(),
                        "expected " + std::to_string(needed) + " numbers per vertex, got " +
                            std::to_string(count));
    }
    for (std::size_t column = 0; column < needed; ++column) {
      if (column < 3) check_coordinate(file, lines.line_number(), "", values[column]);
      builder.set(vertex, column, values[column]);
    }
  }
  return builder.finish(file, vertex_count);
}

}  // namespace

PointCloud read_point_cloud(const std::string& path) {
  using Reader = PointCloud (*)(const std::string&, std::string_view);
  Reader reader = nullptr;
  switch (detail::input_format(path)) {
    case detail::InputFormat::Ply: reader = detail::read_ply; break;
    case detail::InputFormat::Xyz: reader = read_xyz; break;
    case detail::InputFormat::Csv: reader = read_csv; break;
    case detail::InputFormat::Off: reader = read_off; break;
    case detail::InputFormat::Pcd: reader = detail::read_pcd; break;
    case detail::InputFormat::Las: reader = detail::read_las; break;
  }
  const detail::FileBytes bytes = detail::load_file(path);
  return reader(path, bytes.view());
}

detail::InputFormat detail::input_format(const std::string& path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) throw InputError(path + ": is a directory");
  const std::string extension = lower_case(std::filesystem::path(path).extension().string());
  if (extension == ".ply") return InputFormat::Ply;
  if (extension == ".xyz" || extension == ".txt") return InputFormat::Xyz;
  if (extension == ".csv") return InputFormat::Csv;
  if (extension == ".off") return InputFormat::Off;
  if (extension == ".pcd") return InputFormat::Pcd;
  if (extension == ".las") return InputFormat::Las;
  if (extension == ".laz") detail::throw_laz_error(path, "");
  if (extension.empty())
    throw InputError(path + ": no file extension to tell the format (accepted: " + accepted_extensions + ")");
  throw InputError(path + ": unknown file extension " + quote_token(extension) + " (accepted: " + accepted_extensions + ")");
}

}  // namespace vcm
