// src/io/read_support.h — internal helpers shared by the point-cloud readers (not installed).
//
// Every reader gets the whole file as one buffer (FileBytes) and fills the final PointCloud arrays
// through a PointCloudBuilder, whose row capacity the reader bounds by the file's size. Errors
// are vcm::InputError with one line, "file:line: what" (or "file: what" where no line applies).
#pragma once

#include "vcm/io/point_cloud.h"

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// The formats read_point_cloud() reads.
enum class InputFormat { Ply, Xyz, Csv, Off, Pcd, Las };

/// The format of a path, by its extension (any case; .txt is Xyz).
/// @throws InputError "path: is a directory", the LAZ message for .laz (las_reader.h), "path: no
///         file extension to tell the format (accepted: ...)", "path: unknown file extension ..."
[[nodiscard]] InputFormat input_format(const std::string& path);

/// Throws InputError "file:line: what", or "file: what" when line is 0.
/// @param[in] file  the path as the user gave it
/// @param[in] line  1-based line number, 0 for none
/// @param[in] what  the problem, without a trailing period
[[noreturn]] void throw_input_error(const std::string& file, std::size_t line,
                                    const std::string& what);

/// The bytes of a whole file, read in one go.
class FileBytes {
 public:
  [[nodiscard]] std::string_view view() const { return {data_.get(), size_}; }

 private:
  friend FileBytes load_file(const std::string& path);
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
};

/// Reads a whole file.
/// @param[in] path  file to read
/// @throws InputError "path: cannot open file (reason)", "path: is a directory", read errors,
///         "path: too large to read into memory (N bytes)"
[[nodiscard]] FileBytes load_file(const std::string& path);

/// A regular file mapped read-only, for a reader that passes over it once: the pages it has
/// passed are handed back with release_before(), so that a file larger than memory is read with
/// a resident set of about one chunk (read_point_chunks.h).
class MappedFile {
 public:
  /// @throws InputError as load_file() does, and "path: not a regular file" for pipes and devices
  explicit MappedFile(const std::string& path);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  [[nodiscard]] std::string_view view() const { return {data_, size_}; }

  /// Drops the whole pages before `offset` from memory; a later read of them maps them again
  /// from the file (the page cache), so view() stays valid.
  void release_before(std::size_t offset);

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;  //!< bytes already handed back, a multiple of the page size
};

/// Asks the kernel to back a large buffer that is about to be filled with huge pages
/// (madvise MADV_HUGEPAGE; a hint, ignored where unsupported). First-touch page faults, one per
/// 4 KiB page otherwise, cost more than the parsing itself on some virtual machines.
/// @param[in] data   start of the buffer
/// @param[in] bytes  its size; buffers under 4 MiB are left alone
void advise_huge_pages(void* data, std::size_t bytes);

/// Parses exactly one number (std::from_chars, plus an optional leading '+'; "nan", "inf" and
/// out-of-range magnitudes, which become ±inf or ±0, are accepted). Independent of the locale.
/// @param[in]  token  the characters of the number, no surrounding whitespace
/// @param[out] value  the number when true is returned, untouched otherwise
/// @return false when token is not entirely one number
[[nodiscard]] bool parse_double(std::string_view token, double& value);

/// token in single quotes for a message, cut to 40 bytes ("'abc'", "'aaaa...'"); control bytes
/// are written as \xNN ("'a\x00b'"), so the message stays one printable line.
[[nodiscard]] std::string quote_token(std::string_view token);

/// Throws InputError "file:line: coordinate is not finite (nan)" unless value is finite.
/// @param[in] file   the path for the message
/// @param[in] line   1-based line, 0 for none
/// @param[in] where  prefix placed before the text when not empty ("vertex 17 of 1000: ")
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

/// Fills a PointCloud in place: positions #capacity by 3 and extras #capacity by E are allocated
/// once, and set() writes each value where it belongs.
class PointCloudBuilder {
 public:
  /// @param[in] column_names  every per-point column, file order
  /// @param[in] xyz_columns   indices of x, y, z in column_names
  /// @param[in] row_capacity  rows to allocate: at most the rows the file can hold, as bounded by
  ///                          its size, never a count taken on trust from a header
  PointCloudBuilder(const std::vector<std::string>& column_names,
                    const std::array<std::size_t, 3>& xyz_columns, std::size_t row_capacity);
  // destinations_ point into cloud_'s buffers: a copy would write into the original's.
  PointCloudBuilder(const PointCloudBuilder&) = delete;
  PointCloudBuilder& operator=(const PointCloudBuilder&) = delete;

  /// Stores one value. @pre row < row_capacity, column < column_names.size()
  void set(std::size_t row, std::size_t column, double value) {
    destinations_[column][row * strides_[column]] = value;
  }

  /// The cloud of the first row_count rows.
  /// @param[in] file       the path, for messages
  /// @param[in] row_count  rows filled, <= row_capacity
  /// @throws InputError "file: no points" or "file: 3 points, at least 4 are needed"
  [[nodiscard]] PointCloud finish(const std::string& file, std::size_t row_count);

 private:
  PointCloud cloud_;
  std::size_t row_capacity_;
  std::vector<double*> destinations_;  //!< per column: its first value
  std::vector<std::size_t> strides_;   //!< per column: distance between rows (3 or 1)
};

}  // namespace vcm::detail
