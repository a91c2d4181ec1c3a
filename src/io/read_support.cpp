// src/io/read_support.cpp — file loading, number parsing and the PointCloudBuilder of the readers.
#include "io/read_support.h"

#include "vcm/errors.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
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

/// The value of a number whose magnitude from_chars found out of range: ±inf when it is huge,
/// ±0 when it is tiny. The exponent's sign tells which ("1e999", "-1e-999"); without an exponent
/// a number >= 1 can only overflow and one < 1 only underflow.
double out_of_range_value(std::string_view number) {
  const bool negative = number.front() == '-';
  const std::size_t exponent = number.find_first_of("eE");
  bool huge = false;
  if (exponent != std::string_view::npos) {
    huge = exponent + 1 < number.size() && number[exponent + 1] != '-';
  } else {
    const std::string_view integer_part = number.substr(0, number.find('.'));
    huge = integer_part.find_first_of("123456789") != std::string_view::npos;
  }
  const double magnitude = huge ? std::numeric_limits<double>::infinity() : 0.0;
  return negative ? -magnitude : magnitude;
}

}  // namespace

void throw_input_error(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw InputError(file + ": " + what);
  throw InputError(file + ":" + std::to_string(line) + ": " + what);
}

void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::size_t page = 4096;
  if (bytes < (std::size_t{4} << 20)) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

FileBytes load_file(const std::string& path) {
  const FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.get() < 0) throw_input_error(path, 0, "cannot open file (" + errno_text(errno) + ")");
  struct stat status {};
  if (::fstat(file.get(), &status) != 0) {
    throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
  }
  if (S_ISDIR(status.st_mode)) throw_input_error(path, 0, "is a directory");

  // A regular file is read in one go at its size (+1 to see the end); anything else grows.
  FileBytes bytes;
  std::size_t capacity =
      S_ISREG(status.st_mode) ? static_cast<std::size_t>(status.st_size) + 1 : std::size_t{1} << 16;
  const auto allocate = [&](std::size_t size) {
    try {
      return std::make_unique_for_overwrite<char[]>(size);
    } catch (const std::bad_alloc&) {
      throw_input_error(path, 0,
                        "too large to read into memory (" + std::to_string(size) + " bytes)");
    }
  };
  bytes.data_ = allocate(capacity);
  advise_huge_pages(bytes.data_.get(), capacity);
  for (;;) {
    if (bytes.size_ == capacity) {
      auto grown = allocate(2 * capacity);
      std::memcpy(grown.get(), bytes.data_.get(), bytes.size_);
      bytes.data_ = std::move(grown);
      capacity *= 2;
    }
    const ssize_t count =
        ::read(file.get(), bytes.data_.get() + bytes.size_, capacity - bytes.size_);
    if (count < 0) {
      if (errno == EINTR) continue;
      throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
    }
    if (count == 0) return bytes;
    bytes.size_ += static_cast<std::size_t>(count);
  }
}

MappedFile::MappedFile(const std::string& path) {
  const FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.get() < 0) throw_input_error(path, 0, "cannot open file (" + errno_text(errno) + ")");
  struct stat status {};
  if (::fstat(file.get(), &status) != 0) throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
  if (S_ISDIR(status.st_mode)) throw_input_error(path, 0, "is a directory");
  if (!S_ISREG(status.st_mode)) throw_input_error(path, 0, "not a regular file");
  size_ = static_cast<std::size_t>(status.st_size);
  if (size_ == 0) return;  // mmap refuses a length of 0; the view stays empty
  void* mapped = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, file.get(), 0);
  if (mapped == MAP_FAILED) throw_input_error(path, 0, "cannot read file (" + errno_text(errno) + ")");
  data_ = static_cast<const char*>(mapped);
  (void)::madvise(mapped, size_, MADV_SEQUENTIAL);
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

void MappedFile::release_before(std::size_t offset) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t end = std::min(offset, size_) / page * page;
  if (end <= released_) return;
  // MADV_DONTNEED on a private mapping that was only read: the pages go, and the file's bytes
  // come back on the next touch.
  (void)::madvise(const_cast<char*>(data_) + released_, end - released_, MADV_DONTNEED);
  released_ = end;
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
    parsed = out_of_range_value(std::string_view(first, static_cast<std::size_t>(last - first)));
  } else if (error != std::errc()) {
    return false;
  }
  value = parsed;
  return true;
}

std::string quote_token(std::string_view token) {
  constexpr std::size_t max_shown = 40;
  std::string text = "'";  // appended piece by piece: "'" + std::string trips GCC 12's -Wrestrict
  // Control bytes (NUL, ESC, CR, ...) are shown as \xNN: raw, they cut the message short (NUL
  // ends the C string that is printed) or act on the terminal. Bytes >= 0x80 stay (UTF-8 names).
  for (const char c : token.substr(0, max_shown)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7F) {
      text.push_back(c);
      continue;
    }
    constexpr const char* hex = "0123456789ABCDEF";
    text.append("\\x");
    text.push_back(hex[byte >> 4]);
    text.push_back(hex[byte & 0xF]);
  }
  if (token.size() > max_shown) text.append("...");
  text.append("'");
  return text;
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

PointCloudBuilder::PointCloudBuilder(const std::vector<std::string>& column_names,
                                     const std::array<std::size_t, 3>& xyz_columns,
                                     std::size_t row_capacity)
    : row_capacity_(row_capacity),
      destinations_(column_names.size()),
      strides_(column_names.size()) {
  const auto rows = static_cast<Eigen::Index>(row_capacity);
  const auto extra_count = static_cast<Eigen::Index>(column_names.size() - 3);
  cloud_.positions.resize(rows, 3);
  cloud_.extra_values.resize(rows, extra_count);
  advise_huge_pages(cloud_.positions.data(), row_capacity * 3 * sizeof(double));
  advise_huge_pages(cloud_.extra_values.data(),
                    row_capacity * static_cast<std::size_t>(extra_count) * sizeof(double));
  // x y z go to their position column (row-major, stride 3), the others to the next extra
  // column (column-major, stride 1), in file order. Without rows, data() is null and null + 1 is
  // undefined (UBSan, found by fuzz/): the destinations stay null, set() is never called then.
  Eigen::Index extra = 0;
  for (std::size_t column = 0; column < column_names.size(); ++column) {
    const auto axis = std::find(xyz_columns.begin(), xyz_columns.end(), column);
    if (axis != xyz_columns.end()) {
      destinations_[column] =
          row_capacity == 0 ? nullptr : cloud_.positions.data() + (axis - xyz_columns.begin());
      strides_[column] = 3;
      continue;
    }
    cloud_.extra_names.push_back(column_names[column]);
    destinations_[column] = row_capacity == 0 ? nullptr : cloud_.extra_values.col(extra).data();
    ++extra;
    strides_[column] = 1;
  }
}

PointCloud PointCloudBuilder::finish(const std::string& file, std::size_t row_count) {
  if (row_count == 0) throw_input_error(file, 0, "no points");
  if (row_count < 4) {
    throw_input_error(file, 0, std::to_string(row_count) + " points, at least 4 are needed");
  }
  if (row_count < row_capacity_) {
    const auto rows = static_cast<Eigen::Index>(row_count);
    cloud_.positions.conservativeResize(rows, 3);
    cloud_.extra_values.conservativeResize(rows, cloud_.extra_values.cols());
  }
  return std::move(cloud_);
}

}  // namespace vcm::detail
