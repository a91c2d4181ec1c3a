// tests/render/inflate.h — an independent reader of the PNGs that vcm writes, for the tests: a
// deflate decoder for stored and fixed-Huffman blocks (RFC 1951 §3.2.4, §3.2.6; dynamic blocks
// are refused, vcm never writes them), the zlib wrapper with its Adler-32, and PNG's five row
// filters undone. In: the PNG's bytes. Out: width, height and the RGB pixels, or a failure.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm::testing {

class BitReader {
 public:
  explicit BitReader(const std::vector<std::uint8_t>& bytes, std::size_t start) : bytes_(bytes), position_(start * 8) {}
  int bit() {
    if (position_ / 8 >= bytes_.size()) throw std::runtime_error("deflate stream ends early");
    const int value = (bytes_[position_ / 8] >> (position_ % 8)) & 1;
    ++position_;
    return value;
  }
  std::uint32_t bits(int count) {  // least-significant first
    std::uint32_t value = 0;
    for (int k = 0; k < count; ++k) value |= static_cast<std::uint32_t>(bit()) << k;
    return value;
  }
  std::uint32_t code(int count) {  // a Huffman code: most-significant first
    std::uint32_t value = 0;
    for (int k = 0; k < count; ++k) value = (value << 1) | static_cast<std::uint32_t>(bit());
    return value;
  }
  void align() { position_ = (position_ + 7) / 8 * 8; }
  void seek_byte(std::size_t at) { position_ = at * 8; }
  [[nodiscard]] std::size_t byte_position() const { return position_ / 8; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t position_;
};

inline int fixed_literal_or_length(BitReader& reader) {
  std::uint32_t code = reader.code(7);
  if (code <= 0x17) return 256 + static_cast<int>(code);
  code = (code << 1) | static_cast<std::uint32_t>(reader.bit());
  if (code >= 0x30 && code <= 0xbf) return static_cast<int>(code - 0x30);
  if (code >= 0xc0 && code <= 0xc7) return 280 + static_cast<int>(code - 0xc0);
  code = (code << 1) | static_cast<std::uint32_t>(reader.bit());
  return 144 + static_cast<int>(code - 0x190);
}

/// The bytes of the zlib stream `stream` (throws on anything malformed).
inline std::vector<std::uint8_t> zlib_decompress(const std::vector<std::uint8_t>& stream) {
  static constexpr std::array<int, 29> kLengthBase{3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27,
                                                   31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static constexpr std::array<int, 29> kLengthExtra{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static constexpr std::array<int, 30> kDistanceBase{1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385,
                                                     513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static constexpr std::array<int, 30> kDistanceExtra{0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  if (stream.size() < 6 || (stream[0] & 0x0f) != 8 || ((stream[0] << 8) | stream[1]) % 31 != 0) throw std::runtime_error("bad zlib header");
  std::vector<std::uint8_t> out;
  BitReader reader(stream, 2);
  for (bool last = false; !last;) {
    last = reader.bit() == 1;
    const std::uint32_t type = reader.bits(2);
    if (type == 0) {
      reader.align();
      const std::size_t at = reader.byte_position();
      const std::size_t length = stream.at(at) | (stream.at(at + 1) << 8);
      if ((length ^ (stream.at(at + 2) | (stream.at(at + 3) << 8))) != 0xffff) throw std::runtime_error("bad stored length");
      out.insert(out.end(), stream.begin() + at + 4, stream.begin() + at + 4 + length);
      reader.seek_byte(at + 4 + length);
    } else if (type == 1) {
      for (;;) {
        const int symbol = fixed_literal_or_length(reader);
        if (symbol < 256) out.push_back(static_cast<std::uint8_t>(symbol));
        else if (symbol == 256) break;
        else {
          const int index = symbol - 257;
          if (index >= 29) throw std::runtime_error("bad length code");
          const int length = kLengthBase[index] + static_cast<int>(reader.bits(kLengthExtra[index]));
          const auto distance_code = static_cast<int>(reader.code(5));
          if (distance_code >= 30) throw std::runtime_error("bad distance code");
          const int distance = kDistanceBase[distance_code] + static_cast<int>(reader.bits(kDistanceExtra[distance_code]));
          if (distance > static_cast<int>(out.size()) || distance > 32768) throw std::runtime_error("distance too far back");
          for (int k = 0; k < length; ++k) out.push_back(out[out.size() - distance]);
        }
      }
    } else {
      throw std::runtime_error("block type " + std::to_string(type) + " not expected");
    }
  }
  reader.align();
  const std::size_t at = reader.byte_position();
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t byte : out) a = (a + byte) % 65521, b = (b + a) % 65521;
  const std::uint32_t stored = (std::uint32_t{stream.at(at)} << 24) | (std::uint32_t{stream.at(at + 1)} << 16) |
                               (std::uint32_t{stream.at(at + 2)} << 8) | stream.at(at + 3);
  if (stored != ((b << 16) | a)) throw std::runtime_error("Adler-32 mismatch");
  return out;
}

struct DecodedPng {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
};

/// The pixels of an 8-bit RGB PNG with one or more IDAT chunks (throws on anything else).
inline DecodedPng decode_png(const std::vector<std::uint8_t>& png) {
  const auto u32 = [&](std::size_t at) {
    return (std::uint32_t{png.at(at)} << 24) | (std::uint32_t{png.at(at + 1)} << 16) | (std::uint32_t{png.at(at + 2)} << 8) | png.at(at + 3);
  };
  const std::vector<std::uint8_t> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 8 || !std::equal(signature.begin(), signature.end(), png.begin())) throw std::runtime_error("no PNG signature");
  DecodedPng decoded;
  std::vector<std::uint8_t> idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = u32(at);
    const std::string type(png.begin() + at + 4, png.begin() + at + 8);
    if (type == "IHDR") {
      decoded.width = u32(at + 8);
      decoded.height = u32(at + 12);
      if (png.at(at + 16) != 8 || png.at(at + 17) != 2 || png.at(at + 20) != 0) throw std::runtime_error("not 8-bit RGB, non-interlaced");
    } else if (type == "IDAT") {
      idat.insert(idat.end(), png.begin() + at + 8, png.begin() + at + 8 + length);
    }
    at += 12 + length;
  }
  const std::vector<std::uint8_t> rows = zlib_decompress(idat);
  const std::size_t stride = decoded.width * 3;
  if (rows.size() != (stride + 1) * decoded.height) throw std::runtime_error("wrong amount of image data");
  decoded.rgb.resize(stride * decoded.height);
  for (std::size_t y = 0; y < decoded.height; ++y) {
    const std::uint8_t filter = rows[y * (stride + 1)];
    const std::uint8_t* in = &rows[y * (stride + 1) + 1];
    std::uint8_t* row = &decoded.rgb[y * stride];
    for (std::size_t i = 0; i < stride; ++i) {
      const int left = i >= 3 ? row[i - 3] : 0, up = y > 0 ? row[i - stride] : 0, up_left = (i >= 3 && y > 0) ? row[i - stride - 3] : 0;
      int prediction = 0;
      if (filter == 1) prediction = left;
      else if (filter == 2) prediction = up;
      else if (filter == 3) prediction = (left + up) / 2;
      else if (filter == 4) {
        const int p = left + up - up_left, pa = std::abs(p - left), pb = std::abs(p - up), pc = std::abs(p - up_left);
        prediction = (pa <= pb && pa <= pc) ? left : (pb <= pc ? up : up_left);
      } else if (filter != 0) throw std::runtime_error("bad filter type");
      row[i] = static_cast<std::uint8_t>(in[i] + prediction);
    }
  }
  return decoded;
}

}  // namespace vcm::testing
