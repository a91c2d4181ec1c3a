// src/io/read_point_chunks.cpp — the streamed readers of read_point_chunks.h: one pass over the
// mapped file, rows gathered into a chunk, the pages behind the parse handed back at each chunk.
#include "vcm/io/read_point_chunks.h"

#include "io/las_reader.h"
#include "io/pcd_header.h"
#include "io/pcd_reader.h"
#include "io/ply_reader.h"
#include "io/read_support.h"
#include "io/text_rows.h"
#include "vcm/io/read_point_cloud.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vcm {
namespace {

using detail::LineReader;
using detail::MappedFile;

/// Rows gathered into chunks; each full chunk goes to the consumer, then the file's pages before
/// the parse are handed back.
class ChunkSink {
 public:
  ChunkSink(const std::string& file, std::size_t chunk_rows, const PointChunkConsumer& consume, MappedFile* mapped)
      : file_(file), chunk_(static_cast<Eigen::Index>(chunk_rows), 3), consume_(consume), mapped_(mapped) {}

  /// Adds one row; `parsed` is the byte offset in the file up to which everything was read.
  void add(double x, double y, double z, std::size_t parsed) {
    chunk_.row(filled_++) << x, y, z;
    if (filled_ == chunk_.rows()) flush(parsed);
  }

  /// Hands the last rows out and checks the count as read_point_cloud() does.
  std::uint64_t finish() {
    flush(0);
    if (total_ == 0) detail::throw_input_error(file_, 0, "no points");
    if (total_ < 4) detail::throw_input_error(file_, 0, std::to_string(total_) + " points, at least 4 are needed");
    return total_;
  }

 private:
  void flush(std::size_t parsed) {
    if (filled_ == 0) return;
    total_ += static_cast<std::uint64_t>(filled_);
    if (filled_ == chunk_.rows()) {
      consume_(chunk_);
    } else {
      consume_(chunk_.topRows(filled_).eval());
    }
    filled_ = 0;
    if (mapped_ != nullptr && parsed > 0) mapped_->release_before(parsed);
  }

  const std::string& file_;
  Points chunk_;
  Eigen::Index filled_ = 0;
  std::uint64_t total_ = 0;
  const PointChunkConsumer& consume_;
  MappedFile* mapped_;
};

std::uint64_t stream_xyz(const std::string& file, MappedFile& mapped, ChunkSink& sink) {
  LineReader lines(mapped.view());
  detail::XyzRows rows(file);
  std::string_view line;
  std::array<double, 6> values{};
  while (lines.next(line))
    if (rows.parse(line, lines.line_number(), values)) sink.add(values[0], values[1], values[2], lines.offset());
  return sink.finish();
}

std::uint64_t stream_csv(const std::string& file, MappedFile& mapped, ChunkSink& sink) {
  const std::string_view text = detail::skip_byte_order_mark(mapped.view());
  const std::size_t skipped = mapped.view().size() - text.size();
  LineReader lines(text);
  const detail::CsvColumns columns = detail::read_csv_header(file, lines);
  std::string_view line;
  std::vector<double> values;
  std::vector<std::string_view> fields;
  while (lines.next(line))
    if (detail::parse_csv_row(file, columns, line, lines.line_number(), values, fields))
      sink.add(values[columns.xyz[0]], values[columns.xyz[1]], values[columns.xyz[2]], skipped + lines.offset());
  return sink.finish();
}

std::uint64_t stream_ply(const std::string& file, MappedFile& mapped, const detail::PlyVertexRecords& records, ChunkSink& sink) {
  const std::string_view bytes = mapped.view();
  // read_ply() checks the count before the coordinates: the same first message.
  if (records.count == 0) detail::throw_input_error(file, 0, "no points");
  if (records.count < 4) detail::throw_input_error(file, 0, std::to_string(records.count) + " points, at least 4 are needed");
  for (std::uint64_t vertex = 0; vertex < records.count; ++vertex) {
    const std::array<double, 3> p = records.position(bytes, vertex);
    for (const double coordinate : p) {
      if (std::isfinite(coordinate)) continue;
      const std::string where = "vertex " + std::to_string(vertex + 1) + " of " + std::to_string(records.count) + ": ";
      detail::check_coordinate(file, 0, where, coordinate);
    }
    sink.add(p[0], p[1], p[2], records.first_byte + (vertex + 1) * records.stride);
  }
  return sink.finish();
}

std::uint64_t stream_las(const std::string& file, MappedFile& mapped, ChunkSink& sink) {
  const std::string_view bytes = mapped.view();
  const detail::LasHeader header = detail::read_las_header(file, bytes);
  for (std::uint64_t point = 0; point < header.point_count; ++point) {
    const std::array<double, 3> p = header.position(bytes, point);
    for (const double coordinate : p)
      if (!std::isfinite(coordinate)) detail::check_coordinate(file, 0, detail::las_point_text(point, header.point_count), coordinate);
    sink.add(p[0], p[1], p[2], header.point_data_offset + (point + 1) * header.record_length);
  }
  return sink.finish();
}

// Read whole, handed out in chunks.
std::uint64_t read_whole(const std::string& path, ChunkSink& sink) {
  const PointCloud cloud = read_point_cloud(path);
  for (Eigen::Index row = 0; row < cloud.positions.rows(); ++row)
    sink.add(cloud.positions(row, 0), cloud.positions(row, 1), cloud.positions(row, 2), 0);
  return sink.finish();
}

}  // namespace

std::uint64_t read_point_chunks(const std::string& path, std::size_t chunk_rows, const PointChunkConsumer& consume) {
  if (chunk_rows == 0) throw std::invalid_argument("read_point_chunks: chunk_rows must be >= 1, got 0");
  const detail::InputFormat format = detail::input_format(path);
  if (format == detail::InputFormat::Off) {
    ChunkSink sink(path, chunk_rows, consume, nullptr);
    return read_whole(path, sink);
  }
  MappedFile mapped(path);
  ChunkSink sink(path, chunk_rows, consume, &mapped);
  switch (format) {
    case detail::InputFormat::Xyz: return stream_xyz(path, mapped, sink);
    case detail::InputFormat::Csv: return stream_csv(path, mapped, sink);
    case detail::InputFormat::Las: return stream_las(path, mapped, sink);
    case detail::InputFormat::Pcd: {
      const auto kept = detail::for_each_binary_pcd_position(
          path, mapped.view(), [&](const std::array<double, 3>& p, std::size_t parsed) { sink.add(p[0], p[1], p[2], parsed); });
      if (kept) return sink.finish();
      ChunkSink whole(path, chunk_rows, consume, nullptr);
      return read_whole(path, whole);
    }
    default: break;
  }
  if (const auto records = detail::ply_vertex_records(path, mapped.view())) return stream_ply(path, mapped, *records, sink);
  if (detail::for_each_ascii_ply_position(path, mapped.view(), [&](const std::array<double, 3>& p, std::size_t parsed) {
        sink.add(p[0], p[1], p[2], parsed);
      }))
    return sink.finish();
  ChunkSink whole(path, chunk_rows, consume, nullptr);
  return read_whole(path, whole);
}

std::optional<std::uint64_t> streamed_point_count(const std::string& path) {
  const detail::InputFormat format = detail::input_format(path);
  if (format == detail::InputFormat::Off) return std::nullopt;
  MappedFile mapped(path);
  if (format == detail::InputFormat::Las) return detail::read_las_header(path, mapped.view()).point_count;
  if (format == detail::InputFormat::Pcd) {
    const detail::PcdHeader header = detail::parse_pcd_header(path, mapped.view());
    return header.encoding == detail::PcdEncoding::Binary ? std::optional(header.points) : std::nullopt;
  }
  if (format == detail::InputFormat::Ply) {
    if (const auto records = detail::ply_vertex_records(path, mapped.view())) return records->count;
    // ASCII: the header's count (the plan's; the reading checks it against the body).
    const detail::PlyHeader header = detail::parse_ply_header(path, mapped.view());
    if (header.format != detail::PlyFormat::Ascii) return std::nullopt;
    for (const detail::PlyElement& element : header.elements)
      if (element.name == "vertex") return element.count;
    return std::nullopt;
  }
  // A line per point at most, the last one perhaps without its '\n'.
  constexpr std::size_t kStep = std::size_t{64} << 20;
  const std::string_view text = mapped.view();
  std::uint64_t lines = !text.empty() && text.back() != '\n' ? 1 : 0;
  for (std::size_t begin = 0; begin < text.size(); begin += kStep) {
    const std::string_view part = text.substr(begin, kStep);
    lines += static_cast<std::uint64_t>(std::count(part.begin(), part.end(), '\n'));
    mapped.release_before(begin + part.size());
  }
  return lines;
}

}  // namespace vcm
