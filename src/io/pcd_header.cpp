// src/io/pcd_header.cpp — PCD header lines and their consistency (pcd_header.h).
#include "io/pcd_header.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>
#include <system_error>

namespace vcm::detail {
namespace {

/// The tokens of one header line after its keyword, and where it was.
struct KeywordLine {
  std::size_t line = 0;  //!< 0 when the keyword did not appear
  std::vector<std::string_view> tokens;
};

std::string upper_case(std::string_view text) {
  std::string upper(text);
  for (char& c : upper) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return upper;
}

std::uint64_t parse_unsigned(const std::string& file, const KeywordLine& entry,
                             std::string_view keyword, std::string_view token) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) {
    throw_input_error(file, entry.line,
                      "invalid " + std::string(keyword) + " value " + quote_token(token) +
                          " (expected a whole number >= 0)");
  }
  return value;
}

/// The single value of a WIDTH / HEIGHT / POINTS line.
std::uint64_t single_count(const std::string& file, const KeywordLine& entry,
                           std::string_view keyword) {
  if (entry.tokens.size() != 1) {
    throw_input_error(
        file, entry.line,
        std::string(keyword) + " takes one number, got " + std::to_string(entry.tokens.size()));
  }
  return parse_unsigned(file, entry, keyword, entry.tokens[0]);
}

/// SIZE, TYPE and COUNT name one entry per field.
void check_entry_count(const std::string& file, const KeywordLine& entry, std::string_view keyword,
                       const KeywordLine& fields) {
  if (entry.tokens.size() == fields.tokens.size()) return;
  throw_input_error(file, entry.line,
                    std::string(keyword) + " has " + std::to_string(entry.tokens.size()) +
                        " entries but FIELDS (line " + std::to_string(fields.line) + ") names " +
                        std::to_string(fields.tokens.size()) + " fields");
}

PcdEncoding parse_encoding(const std::string& file, const KeywordLine& data) {
  if (data.tokens.size() != 1) {
    throw_input_error(file, data.line,
                      "DATA takes one of ascii, binary, binary_compressed, got " +
                          std::to_string(data.tokens.size()) + " words");
  }
  const std::string encoding = upper_case(data.tokens[0]);
  if (encoding == "ASCII") return PcdEncoding::Ascii;
  if (encoding == "BINARY") return PcdEncoding::Binary;
  if (encoding == "BINARY_COMPRESSED") return PcdEncoding::BinaryCompressed;
  throw_input_error(file, data.line,
                    "unknown DATA encoding " + quote_token(data.tokens[0]) +
                        " (expected ascii, binary or binary_compressed)");
}

}  // namespace

PcdHeader parse_pcd_header(const std::string& file, std::string_view bytes) {
  constexpr std::array<std::string_view, 10> keywords{"VERSION", "FIELDS", "SIZE",   "TYPE",
                                                      "COUNT",   "WIDTH",  "HEIGHT", "VIEWPOINT",
                                                      "POINTS",  "DATA"};
  enum Keyword { Version, Fields, Size, Type, Count, Width, Height, Viewpoint, Points, Data };
  std::array<KeywordLine, keywords.size()> entries{};

  LineReader lines(bytes);
  std::string_view line;
  while (entries[Data].line == 0) {
    if (!lines.next(line)) {
      throw_input_error(file, 0,
                        lines.line_number() == 0 ? std::string("no points")
                                                 : "no DATA line: the header ends at line " +
                                                       std::to_string(lines.line_number()));
    }
    std::string_view rest = line;
    std::string_view keyword;
    if (!next_token(rest, keyword) || keyword.front() == '#') continue;
    const std::string upper = upper_case(keyword);
    // COLUMNS is the old name of FIELDS (PCD 0.5), which PCL still accepts.
    const auto found = std::find(keywords.begin(), keywords.end(),
                                 upper == "COLUMNS" ? std::string("FIELDS") : upper);
    if (found == keywords.end()) {
      throw_input_error(file, lines.line_number(),
                        "unknown PCD header line starting with " + quote_token(keyword) +
                            " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
                            "VIEWPOINT, POINTS or DATA)");
    }
    KeywordLine& entry = entries[static_cast<std::size_t>(found - keywords.begin())];
    if (entry.line != 0) {
      throw_input_error(file, lines.line_number(),
                        "second " + std::string(*found) + " line (the first is line " +
                            std::to_string(entry.line) + ")");
    }
    entry.line = lines.line_number();
    std::string_view token;
    while (next_token(rest, token)) {
      // A '#' after the values starts a comment, as on a line of its own.
      if (token.front() == '#') break;
      entry.tokens.push_back(token);
    }
  }

  PcdHeader header;
  header.data_offset = lines.offset();
  header.data_line = entries[Data].line;
  header.encoding = parse_encoding(file, entries[Data]);

  for (const Keyword required : {Fields, Size, Type}) {
    if (entries[required].line == 0) {
      throw_input_error(
          file, header.data_line,
          "the header has no " + std::string(keywords[required]) + " line before DATA");
    }
  }
  const KeywordLine& fields = entries[Fields];
  header.fields_line = fields.line;
  if (fields.tokens.empty()) throw_input_error(file, fields.line, "FIELDS names no field");
  check_entry_count(file, entries[Size], "SIZE", fields);
  check_entry_count(file, entries[Type], "TYPE", fields);
  if (entries[Count].line != 0) check_entry_count(file, entries[Count], "COUNT", fields);

  // Each value of a point takes at least one byte (binary) or one character (ASCII), so a point
  // of more values than the file has bytes cannot be there; checking this bounds every sum below.
  const std::uint64_t value_limit = bytes.size();
  std::uint64_t values_per_point = 0;
  for (std::size_t index = 0; index < fields.tokens.size(); ++index) {
    PcdField field;
    field.name = std::string(fields.tokens[index]);
    const std::string_view type = entries[Type].tokens[index];
    if (type != "I" && type != "U" && type != "F") {
      throw_input_error(file, entries[Type].line,
                        "unknown TYPE " + quote_token(type) + " of field " +
                            quote_token(field.name) + " (expected I, U or F)");
    }
    field.type = type.front();
    field.size = parse_unsigned(file, entries[Size], "SIZE", entries[Size].tokens[index]);
    const bool size_fits = field.type == 'F' ? field.size == 4 || field.size == 8
                                             : field.size == 1 || field.size == 2 ||
                                                   field.size == 4 || field.size == 8;
    if (!size_fits) {
      throw_input_error(file, entries[Size].line,
                        "field " + quote_token(field.name) + " has TYPE " + std::string(type) +
                            " and SIZE " + std::string(entries[Size].tokens[index]) +
                            " (F takes 4 or 8 bytes, I and U 1, 2, 4 or 8)");
    }
    if (entries[Count].line != 0) {
      field.count = parse_unsigned(file, entries[Count], "COUNT", entries[Count].tokens[index]);
      if (field.count == 0) {
        throw_input_error(file, entries[Count].line,
                          "field " + quote_token(field.name) + " has COUNT 0 (at least 1)");
      }
    }
    if (field.count > value_limit - values_per_point) {
      throw_input_error(file, entries[Count].line,
                        "COUNT claims more values per point than the file's " +
                            std::to_string(bytes.size()) + " bytes can hold");
    }
    values_per_point += field.count;
    header.fields.push_back(std::move(field));
  }

  // The number of points: POINTS, which must equal WIDTH × HEIGHT where both are given.
  const bool has_width = entries[Width].line != 0;
  const bool has_points = entries[Points].line != 0;
  if (!has_width && !has_points) {
    throw_input_error(file, header.data_line, "the header has no WIDTH or POINTS line before DATA");
  }
  if (has_width) {
    const std::uint64_t width = single_count(file, entries[Width], "WIDTH");
    const std::uint64_t height =
        entries[Height].line != 0 ? single_count(file, entries[Height], "HEIGHT") : 1;
    if (height != 0 && width > std::numeric_limits<std::uint64_t>::max() / height) {
      throw_input_error(
          file, entries[Width].line,
          "WIDTH " + std::to_string(width) + " x HEIGHT " + std::to_string(height) + " overflows");
    }
    header.points = width * height;
    if (has_points) {
      const std::uint64_t points = single_count(file, entries[Points], "POINTS");
      if (points != header.points) {
        throw_input_error(file, entries[Points].line,
                          "POINTS " + std::to_string(points) + " differs from WIDTH " +
                              std::to_string(width) + " x HEIGHT " + std::to_string(height) +
                              " = " + std::to_string(header.points));
      }
    }
  } else {
    header.points = single_count(file, entries[Points], "POINTS");
  }
  if (entries[Viewpoint].line != 0) {
    // The sensor's pose (translation, quaternion); PCL does not apply it to the points either.
    const KeywordLine& viewpoint = entries[Viewpoint];
    double ignored = 0.0;
    const bool numeric =
        std::all_of(viewpoint.tokens.begin(), viewpoint.tokens.end(),
                    [&](std::string_view token) { return parse_double(token, ignored); });
    if (viewpoint.tokens.size() != 7 || !numeric) {
      throw_input_error(file, viewpoint.line, "VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)");
    }
  }
  return header;
}

}  // namespace vcm::detail
