// src/io/read_support.cpp — file loading, number parsing and table splitting for the readers.
#include "io/read_support.h"

#include "vcm/errors.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <system_error>

namespace vcm::detail {
namespace {

/// Closes a POSIX file descriptor when it goes out of scope.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

std::string errno_text(int error_number) { return std::strerror(error_number); }

}  // namespace

void throw_input_error(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw InputError(file + ": " + what);
  throw InputError(file + ":" + std::to_string(line) + ": " + what);
}

std::string load_file(const std::string& path) {
  const FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.get() < 0) throw_input_error(path, 0, "cannot open file (" + errno_text(errno) + ")");
  struct stat status {};
  if (::fstat(file.get(), &status) != 0) {
    throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
  }
  if (S_ISDIR(status.st_mode)) throw_input_error(path, 0, "is a directory");

  // Regular files are read in one go at their size; pipes and the like grow as they are read.
  std::string bytes;
  std::size_t used = 0;
  std::size_t capacity = S_ISREG(status.st_mode) ? static_cast<std::size_t>(status.st_size) : 0;
  bytes.resize(capacity < 4096 ? 4096 : capacity + 1);
  for (;;) {
    if (used == bytes.size()) bytes.resize(bytes.size() * 2);
    const ssize_t count = ::read(file.get(), bytes.data() + used, bytes.size() - used);
    if (count < 0) {
      if (errno == EINTR) continue;
      throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
    }
    if (count == 0) break;
    used += static_cast<std::size_t>(count);
  }
  bytes.resize(used);
  return bytes;
}

bool parse_double(std::string_view token, double& value) {
  const char* first = token.data();
  const char* const last = first + token.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && (*first == '+' || *first == '-')) return false;
  }
  if (first == last) return false;
  double parsed = 0.0;
  const auto [end, error] = std::from_chars(first, last, parsed, std::chars_format::general);
  if (end != last) return false;
  if (error == std::errc::result_out_of_range) {
    // from_chars leaves the value alone when it does not fit; strtod gives ±HUGE_VAL or ±0.
    const std::string copy(first, last);
    parsed = std::strtod(copy.c_str(), nullptr);
  } else if (error != std::errc()) {
    return false;
  }
  value = parsed;
  return true;
}

std::string quote_token(std::string_view token) {
  constexpr std::size_t max_shown = 40;
  if (token.size() <= max_shown) return "'" + std::string(token) + "'";
  return "'" + std::string(token.substr(0, max_shown)) + "...'";
}

void check_coordinate(const std::string& file, std::size_t line, const std::string& where,
                      double value) {
  if (std::isfinite(value)) return;
  const char* shown = std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  throw_input_error(file, line, where + "coordinate is not finite (" + shown + ")");
}

std::string_view trim_blanks(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

bool LineReader::next(std::string_view& line) {
  if (offset_ >= text_.size()) return false;
  const std::size_t newline = text_.find('\n', offset_);
  const std::size_t end = newline == std::string_view::npos ? text_.size() : newline;
  line = text_.substr(offset_, end - offset_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  offset_ = newline == std::string_view::npos ? text_.size() : newline + 1;
  ++line_number_;
  return true;
}

PointCloud make_point_cloud(const std::string& file, const ParsedTable& table) {
  const std::size_t column_count = table.column_names.size();
  const std::size_t row_count = column_count == 0 ? 0 : table.values.size() / column_count;
  if (row_count == 0) throw_input_error(file, 0, "no points");
  if (row_count < 4) {
    throw_input_error(file, 0, std::to_string(row_count) + " points, at least 4 are needed");
  }

  // Extras are every column that is not x, y or z, in file order.
  std::vector<std::size_t> extra_columns;
  PointCloud cloud;
  for (std::size_t column = 0; column < column_count; ++column) {
    const bool is_position = column == table.xyz_columns[0] || column == table.xyz_columns[1] ||
                             column == table.xyz_columns[2];
    if (is_position) continue;
    extra_columns.push_back(column);
    cloud.extra_names.push_back(table.column_names[column]);
  }

  const auto rows = static_cast<Eigen::Index>(row_count);
  cloud.positions.resize(rows, 3);
  cloud.extra_values.resize(rows, static_cast<Eigen::Index>(extra_columns.size()));
  for (Eigen::Index row = 0; row < rows; ++row) {
    const double* row_values = table.values.data() + static_cast<std::size_t>(row) * column_count;
    for (int axis = 0; axis < 3; ++axis) {
      cloud.positions(row, axis) = row_values[table.xyz_columns[static_cast<std::size_t>(axis)]];
    }
  }
  for (std::size_t extra = 0; extra < extra_columns.size(); ++extra) {
    double* destination = cloud.extra_values.col(static_cast<Eigen::Index>(extra)).data();
    for (std::size_t row = 0; row < row_count; ++row) {
      destination[row] = table.values[row * column_count + extra_columns[extra]];
    }
  }
  return cloud;
}

}  // namespace vcm::detail
