// src/render/png.cpp — encode_png and write_png: row filters, the zlib stream
// (render/zlib_stream.h), the chunks, and the temporary file that is renamed when complete.
#include "vcm/render/png.h"

#include "render/zlib_stream.h"
#include "vcm/errors.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string_view>

namespace vcm {
namespace {

constexpr int kBytesPerPixel = 3;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

// PNG §9.4: the Paeth predictor, the neighbour (left, up, up-left) closest to left + up − up-left.
std::uint8_t paeth(int left, int up, int up_left) {
  const int estimate = left + up - up_left;
  const int to_left = std::abs(estimate - left), to_up = std::abs(estimate - up), to_up_left = std::abs(estimate - up_left);
  if (to_left <= to_up && to_left <= to_up_left) return static_cast<std::uint8_t>(left);
  if (to_up <= to_up_left) return static_cast<std::uint8_t>(up);
  return static_cast<std::uint8_t>(up_left);
}

/// Appends the filter type byte and `row` filtered by the filter of the smallest sum of
/// |filtered byte as signed| (previous: the row above, zeros for the first row).
void append_filtered_row(std::vector<std::uint8_t>& out, const std::uint8_t* row, const std::uint8_t* previous, std::size_t size) {
  std::array<std::vector<std::uint8_t>, 5> filtered;
  std::size_t best = 0;
  long best_cost = -1;
  for (std::size_t type = 0; type < filtered.size(); ++type) {
    std::vector<std::uint8_t>& bytes = filtered[type];
    bytes.resize(size);
    long cost = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const int left = i >= kBytesPerPixel ? row[i - kBytesPerPixel] : 0;
      const int up = previous[i];
      const int up_left = i >= kBytesPerPixel ? previous[i - kBytesPerPixel] : 0;
      int prediction = 0;
      switch (type) {
        case 1: prediction = left; break;
        case 2: prediction = up; break;
        case 3: prediction = (left + up) / 2; break;
        case 4: prediction = paeth(left, up, up_left); break;
        default: break;
      }
      bytes[i] = static_cast<std::uint8_t>(row[i] - prediction);
      cost += std::abs(static_cast<int>(static_cast<std::int8_t>(bytes[i])));
    }
    if (best_cost < 0 || cost < best_cost) best = type, best_cost = cost;
  }
  out.push_back(static_cast<std::uint8_t>(best));
  out.insert(out.end(), filtered[best].begin(), filtered[best].end());
}

void append_chunk(std::vector<std::uint8_t>& png, std::string_view type, const std::vector<std::uint8_t>& data) {
  put_u32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png.insert(png.end(), type.begin(), type.end());
  png.insert(png.end(), data.begin(), data.end());
  put_u32(png, detail::crc32(std::span<const std::uint8_t>(png.data() + start, png.size() - start)));
}

[[noreturn]] void fail(const std::string& path, int error_number) {
  throw OutputError(path + ": cannot write (" + std::strerror(error_number) + ")");
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image) {
  const std::size_t row_size = static_cast<std::size_t>(image.width()) * kBytesPerPixel;
  std::vector<std::uint8_t> rows;
  rows.reserve((row_size + 1) * image.height());
  const std::vector<std::uint8_t> zero_row(row_size, 0);
  for (int y = 0; y < image.height(); ++y) {
    const std::uint8_t* row = image.rgb().data() + y * row_size;
    append_filtered_row(rows, row, y == 0 ? zero_row.data() : row - row_size, row_size);
  }
  std::vector<std::uint8_t> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> header;
  put_u32(header, static_cast<std::uint32_t>(image.width()));
  put_u32(header, static_cast<std::uint32_t>(image.height()));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, truecolour, deflate, adaptive filters, no interlace
  append_chunk(png, "IHDR", header);
  append_chunk(png, "IDAT", detail::zlib_compress(rows));
  append_chunk(png, "IEND", {});
  return png;
}

void write_png(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> png = encode_png(image);
  // A fresh name with O_EXCL, so that two writers never share a temporary file; mode 0666 lets
  // the umask decide, as for any new file.
  constexpr std::string_view alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device entropy;
  std::mt19937 generator(entropy());
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::string temporary;
  int descriptor = -1;
  for (int attempt = 0; attempt < 100 && descriptor < 0; ++attempt) {
    std::string suffix(6, 'X');
    for (char& c : suffix) c = alphabet[pick(generator)];
    temporary = path + ".tmp-" + suffix;
    descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (descriptor < 0 && errno != EEXIST) fail(path, errno);
  }
  if (descriptor < 0) fail(path, EEXIST);
  const auto give_up = [&](int error_number) {
    ::close(descriptor);
    ::unlink(temporary.c_str());
    fail(path, error_number);
  };
  for (std::size_t written = 0; written < png.size();) {
    const ssize_t count = ::write(descriptor, png.data() + written, png.size() - written);
    if (count < 0) {
      if (errno == EINTR) continue;
      give_up(errno);
    }
    written += static_cast<std::size_t>(count);
  }
  if (::close(descriptor) != 0) {
    const int error_number = errno;
    ::unlink(temporary.c_str());
    fail(path, error_number);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error_number = errno;
    ::unlink(temporary.c_str());
    fail(path, error_number);
  }
}

}  // namespace vcm
