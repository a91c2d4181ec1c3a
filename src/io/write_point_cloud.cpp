// src/io/write_point_cloud.cpp — PLY, CSV, PCD and LAS output through a temporary file that is
// renamed (the PCD header and rows: pcd_writer.cpp; the LAS header and records: las_writer.cpp).
//
// Rows are formatted in blocks, in parallel (memcpy for binary, std::to_chars for text, which
// gives the shortest text that reads back to the same double), gathered in row order into a 4 MiB
// buffer and written with POSIX write(); the temporary file is closed, checked, and renamed onto
// the output only when everything succeeded.
#include "vcm/io/write_point_cloud.h"

#include "io/write_support.h"

#include "io/las_writer.h"
#include "io/pcd_writer.h"
#include "vcm/errors.h"

#include <fcntl.h>
#include <unistd.h>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string_view>

namespace vcm {
namespace {

using detail::format_number;
using detail::store_little_endian;

enum class OutputFormat { Ply, Csv, Pcd, Las };

/// A file "final_path.tmp-XXXXXX" next to the output. It is removed when this object goes away,
/// unless commit() renamed it onto the output first.
class TemporaryOutput {
 public:
  explicit TemporaryOutput(std::string final_path) : final_path_(std::move(final_path)) {
    constexpr std::string_view alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    std::random_device entropy;
    std::mt19937 generator(entropy());
    std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
    for (int attempt = 0; attempt < 100; ++attempt) {
      std::string suffix(6, 'X');
      for (char& c : suffix) c = alphabet[pick(generator)];
      temporary_path_ = final_path_ + ".tmp-" + suffix;
      // O_EXCL: never reuse another writer's file; mode 0666 lets the umask decide, as for any
      // new file (mkstemp would force 0600 onto the renamed output).
      descriptor_ = ::open(temporary_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (descriptor_ >= 0) return;
      if (errno != EEXIST) fail(errno);
    }
    fail(EEXIST);
  }
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;
  ~TemporaryOutput() {
    if (descriptor_ >= 0) ::close(descriptor_);
    if (!committed_) ::unlink(temporary_path_.c_str());
  }

  void write(const char* bytes, std::size_t size) {
    while (size > 0) {
      const ssize_t written = ::write(descriptor_, bytes, size);
      if (written < 0) {
        if (errno == EINTR) continue;
        fail(errno);
      }
      bytes += written;
      size -= static_cast<std::size_t>(written);
    }
  }

  /// Closes the file and renames it onto the output.
  void commit() {
    const int descriptor = descriptor_;
    descriptor_ = -1;
    if (::close(descriptor) != 0) fail(errno);
    if (::rename(temporary_path_.c_str(), final_path_.c_str()) != 0) fail(errno);
    committed_ = true;
  }

 private:
  [[noreturn]] void fail(int error_number) const {
    throw OutputError(final_path_ + ": cannot write (" + std::strerror(error_number) + ")");
  }

  std::string final_path_;
  std::string temporary_path_;
  int descriptor_ = -1;  //!< open while writing, -1 once closed
  bool committed_ = false;
};

/// Collects bytes in a large buffer and hands them to the file a chunk at a time.
class ChunkedWriter {
 public:
  static constexpr std::size_t chunk_bytes = std::size_t{1} << 22;

  explicit ChunkedWriter(TemporaryOutput& output) : output_(output), buffer_(chunk_bytes) {}

  /// A pointer to at least size free bytes; call advance() with the number actually used.
  char* room(std::size_t size) {
    if (buffer_.size() - used_ < size) flush();
    if (buffer_.size() < size) buffer_.resize(size);
    return buffer_.data() + used_;
  }
  void advance(std::size_t size) { used_ += size; }
  void append(std::string_view text) {
    std::memcpy(room(text.size()), text.data(), text.size());
    advance(text.size());
  }
  void flush() {
    output_.write(buffer_.data(), used_);
    used_ = 0;
  }

 private:
  TemporaryOutput& output_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

char* format_integer(char* destination, char* end, double value) {
  return std::to_chars(destination, end, static_cast<std::int32_t>(value)).ptr;
}

void check_columns(const std::vector<OutputColumn>& columns) {
  if (columns.empty()) throw std::invalid_argument("write_point_cloud: no columns to write");
  for (std::size_t column = 0; column < columns.size(); ++column) {
    const std::string& name = columns[column].name;
    const bool clean = !name.empty() && std::none_of(name.begin(), name.end(), [](char c) {
      return std::isspace(static_cast<unsigned char>(c)) ||
             std::iscntrl(static_cast<unsigned char>(c)) || c == ',' || c == '"';
    });
    if (!clean) {
      throw std::invalid_argument("write_point_cloud: column name '" + name +
                                  "' is empty or holds a blank, comma or quote");
    }
    for (std::size_t other = 0; other < column; ++other) {
      if (columns[other].name == name) {
        throw std::invalid_argument("write_point_cloud: duplicate column name '" + name + "'");
      }
    }
  }
}

// The rows' shape and integer columns; first_row numbers the rows in messages.
void check_values(const std::vector<OutputColumn>& columns, const Eigen::Ref<const Eigen::MatrixXd>& values,
                  std::uint64_t first_row) {
  if (static_cast<std::size_t>(values.cols()) != columns.size()) {
    throw std::invalid_argument("write_point_cloud: values has " + std::to_string(values.cols()) +
                                " columns but " + std::to_string(columns.size()) +
                                " columns are described");
  }
  for (std::size_t column = 0; column < columns.size(); ++column) {
    if (!columns[column].integer) continue;
    const auto index = static_cast<Eigen::Index>(column);
    for (Eigen::Index row = 0; row < values.rows(); ++row) {
      const double value = values(row, index);
      const bool whole_int32 = value >= std::numeric_limits<std::int32_t>::min() &&
                               value <= std::numeric_limits<std::int32_t>::max() &&
                               std::floor(value) == value;
      if (!whole_int32) {
        char text[32];
        *format_number(text, text + sizeof(text) - 1, value) = '\0';
        throw std::invalid_argument("write_point_cloud: integer column '" + columns[column].name + "' holds " +
                                    text + " at row " + std::to_string(first_row + static_cast<std::uint64_t>(row)) +
                                    " (0-based), not a whole int32");
      }
    }
  }
}

OutputFormat output_format(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".csv") return OutputFormat::Csv;
  if (extension == ".pcd") return OutputFormat::Pcd;
  if (extension == ".las") return OutputFormat::Las;
  if (extension == ".ply") return OutputFormat::Ply;
  throw OutputError(path + ": cannot write " +
                    (extension.empty() ? std::string("a file without extension")
                                       : "format '" + extension + "'") +
                    " (accepted output extensions: .ply, .csv, .pcd, .las)");
}

void write_ply_header(ChunkedWriter& writer, const std::vector<OutputColumn>& columns,
                      Eigen::Index row_count, bool ascii) {
  std::string header = "ply\nformat ";
  header += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  header += "comment written by vcm\nelement vertex " + std::to_string(row_count) + "\n";
  for (const OutputColumn& column : columns) {
    header += std::string("property ") + (column.integer ? "int " : "double ") + column.name + "\n";
  }
  header += "end_header\n";
  writer.append(header);
}

// Formats the rows in blocks, several blocks at once, and hands the blocks to the file in row
// order (a TBB pipeline: serial numbering, parallel formatting, serial in-order writing).
// format_row(row, destination) writes at most row_bytes and returns the end. 1M rows of 31
// columns as CSV: 2.7 s on one thread. A write error is not thrown inside the pipeline, which
// would leave the blocks in flight undestroyed (LeakSanitizer saw them): it is kept, no further
// block is started or written, and it is rethrown once the pipeline has drained.
template <class FormatRow>
void write_rows(ChunkedWriter& writer, Eigen::Index row_count, std::size_t row_bytes, const FormatRow& format_row) {
  constexpr Eigen::Index kBlockRows = 1024;
  Eigen::Index next_row = 0;
  std::exception_ptr write_error;       // set by the writing stage only, read after the pipeline
  std::atomic<bool> write_failed{false};  // what the numbering stage may read meanwhile
  const auto tokens = static_cast<std::size_t>(2 * tbb::this_task_arena::max_concurrency());
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, Eigen::Index>(tbb::filter_mode::serial_in_order,
                                           [&](tbb::flow_control& control) -> Eigen::Index {
                                             if (next_row >= row_count || write_failed.load()) {
                                               control.stop();
                                               return 0;
                                             }
                                             const Eigen::Index first = next_row;
                                             next_row = std::min(row_count, next_row + kBlockRows);
                                             return first;
                                           }) &
          tbb::make_filter<Eigen::Index, std::vector<char>>(
              tbb::filter_mode::parallel,
              [&](Eigen::Index first) {
                const Eigen::Index last = std::min(row_count, first + kBlockRows);
                std::vector<char> block(static_cast<std::size_t>(last - first) * row_bytes);
                char* position = block.data();
                for (Eigen::Index row = first; row < last; ++row) position = format_row(row, position);
                block.resize(static_cast<std::size_t>(position - block.data()));
                return block;
              }) &
          tbb::make_filter<std::vector<char>, void>(tbb::filter_mode::serial_in_order, [&](const std::vector<char>& block) {
            if (write_error) return;
            try {
              writer.append({block.data(), block.size()});
            } catch (...) {
              write_error = std::current_exception();
              write_failed = true;
            }
          }));
  if (write_error) std::rethrow_exception(write_error);
}

void write_binary_rows(ChunkedWriter& writer, const std::vector<OutputColumn>& columns,
                       const Eigen::Ref<const Eigen::MatrixXd>& values) {
  write_rows(writer, values.rows(), 8 * columns.size(), [&](Eigen::Index row, char* position) {
    for (std::size_t column = 0; column < columns.size(); ++column) {
      const double value = values(row, static_cast<Eigen::Index>(column));
      position = columns[column].integer
                     ? store_little_endian(position, static_cast<std::int32_t>(value))
                     : store_little_endian(position, value);
    }
    return position;
  });
}

/// One text line per row, values separated by separator (' ' for PLY, ',' for CSV).
void write_text_rows(ChunkedWriter& writer, const std::vector<OutputColumn>& columns,
                     const Eigen::Ref<const Eigen::MatrixXd>& values, char separator) {
  constexpr std::size_t max_value_chars = 32;  // "-2.2250738585072014e-308" is 24
  const std::size_t row_chars = (max_value_chars + 1) * columns.size() + 1;
  write_rows(writer, values.rows(), row_chars, [&](Eigen::Index row, char* position) {
    for (std::size_t column = 0; column < columns.size(); ++column) {
      if (column > 0) *position++ = separator;
      const double value = values(row, static_cast<Eigen::Index>(column));
      char* const end = position + max_value_chars;
      position = columns[column].integer ? format_integer(position, end, value)
                                         : format_number(position, end, value);
    }
    *position++ = '\n';
    return position;
  });
}

}  // namespace

struct PointCloudWriter::State {
  State(const std::string& path, const std::vector<OutputColumn>& columns, std::uint64_t row_count, const WriteOptions& options)
      : format(output_format(path)), columns(columns), row_count(row_count), options(options), output(path), writer(output) {}

  OutputFormat format;
  std::vector<OutputColumn> columns;
  std::uint64_t row_count = 0, rows_written = 0;
  WriteOptions options;
  std::vector<detail::PcdColumn> pcd_fields;
  detail::LasLayout las_layout;
  detail::LasGrid las_grid;
  std::array<double, 3> las_low{}, las_high{};
  TemporaryOutput output;
  ChunkedWriter writer;
};

PointCloudWriter::PointCloudWriter(const std::string& path, const std::vector<OutputColumn>& columns, std::uint64_t row_count,
                                   const WriteOptions& options, const std::optional<XyzBounds>& xyz_bounds) {
  const OutputFormat format = output_format(path);
  check_columns(columns);
  // Everything that can be refused is checked before the temporary file exists.
  std::vector<detail::PcdColumn> pcd_fields;
  if (format == OutputFormat::Pcd) pcd_fields = detail::pcd_columns(columns);
  detail::LasLayout las_layout;
  detail::LasGrid las_grid;
  if (format == OutputFormat::Las) {
    las_layout = detail::las_layout(columns);
    if (!xyz_bounds) throw std::invalid_argument("write_point_cloud: a .las output needs the bounds of x y z first");
    // The grid depends on the extreme coordinates only (las_writer.h): two rows holding them.
    Eigen::MatrixXd extremes = Eigen::MatrixXd::Zero(row_count > 0 ? 2 : 0, static_cast<Eigen::Index>(columns.size()));
    if (row_count > 0)
      for (int axis = 0; axis < 3; ++axis) {
        extremes(0, las_layout.xyz[axis]) = xyz_bounds->low[axis];
        extremes(1, las_layout.xyz[axis]) = xyz_bounds->high[axis];
      }
    las_grid = detail::las_grid(las_layout, extremes);
  }
  state_ = std::make_unique<State>(path, columns, row_count, options);
  State& state = *state_;
  state.pcd_fields = std::move(pcd_fields);
  state.las_layout = std::move(las_layout);
  state.las_grid = las_grid;
  if (xyz_bounds)
    for (int axis = 0; axis < 3; ++axis) {
      state.las_low[axis] = xyz_bounds->low[axis];
      state.las_high[axis] = xyz_bounds->high[axis];
    }
  const auto rows = static_cast<Eigen::Index>(row_count);
  if (format == OutputFormat::Csv) {
    std::string header;
    for (const OutputColumn& column : columns) header += (header.empty() ? "" : ",") + column.name;
    state.writer.append(header + "\n");
  } else if (format == OutputFormat::Las) {
    state.writer.append(detail::las_header(state.las_layout, state.las_grid, rows));
  } else if (format == OutputFormat::Pcd) {
    state.writer.append(detail::pcd_header(state.pcd_fields, rows, options.ascii));
  } else {
    write_ply_header(state.writer, columns, rows, options.ascii);
  }
}

PointCloudWriter::~PointCloudWriter() = default;

void PointCloudWriter::write(const Eigen::Ref<const Eigen::MatrixXd>& values) {
  State& state = *state_;
  check_values(state.columns, values, state.rows_written);
  if (state.rows_written + static_cast<std::uint64_t>(values.rows()) > state.row_count)
    throw std::invalid_argument("write_point_cloud: more rows than the " + std::to_string(state.row_count) + " announced");
  if (state.format == OutputFormat::Las) {
    for (int axis = 0; axis < 3; ++axis) {
      const auto column = values.col(state.las_layout.xyz[axis]);
      if (values.rows() > 0 && !(column.minCoeff() >= state.las_low[axis] && column.maxCoeff() <= state.las_high[axis]))
        throw std::invalid_argument("write_point_cloud: a .las row's x y z lies outside the bounds given first");
    }
  }
  state.rows_written += static_cast<std::uint64_t>(values.rows());
  ChunkedWriter& writer = state.writer;
  const std::vector<OutputColumn>& columns = state.columns;
  if (state.format == OutputFormat::Csv) {
    write_text_rows(writer, columns, values, ',');
  } else if (state.format == OutputFormat::Las) {
    write_rows(writer, values.rows(), state.las_layout.record_length, [&](Eigen::Index row, char* position) {
      return detail::format_las_record(state.las_layout, state.las_grid, values, row, position);
    });
  } else if (state.format == OutputFormat::Pcd) {
    write_rows(writer, values.rows(), detail::pcd_row_bytes(state.pcd_fields, state.options.ascii),
               [&](Eigen::Index row, char* position) {
                 return detail::format_pcd_row(state.pcd_fields, values, row, state.options.ascii, position);
               });
  } else if (state.options.ascii) {
    write_text_rows(writer, columns, values, ' ');
  } else {
    write_binary_rows(writer, columns, values);
  }
}

void PointCloudWriter::commit() {
  State& state = *state_;
  if (state.rows_written != state.row_count)
    throw std::invalid_argument("write_point_cloud: " + std::to_string(state.rows_written) + " rows written, " +
                                std::to_string(state.row_count) + " announced");
  state.writer.flush();
  state.output.commit();
}

void check_output_format(const std::string& path) { (void)output_format(path); }

void write_point_cloud(const std::string& path, const std::vector<OutputColumn>& columns,
                       const Eigen::Ref<const Eigen::MatrixXd>& values,
                       const WriteOptions& options) {
  (void)output_format(path);  // the extension is refused first, as before any other check
  check_values(columns, values, 0);
  check_columns(columns);
  std::optional<XyzBounds> bounds;
  if (output_format(path) == OutputFormat::Las) {
    const detail::LasLayout layout = detail::las_layout(columns);
    std::array<double, 3> low{}, high{};
    detail::coordinate_bounds(layout, values, low, high);
    bounds = XyzBounds{{low[0], low[1], low[2]}, {high[0], high[1], high[2]}};
  }
  PointCloudWriter writer(path, columns, static_cast<std::uint64_t>(values.rows()), options, bounds);
  writer.write(values);
  writer.commit();
}

}  // namespace vcm
