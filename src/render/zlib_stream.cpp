// src/render/zlib_stream.cpp — zlib_compress: LZ77 over hash chains with one step of lazy
// matching, coded with deflate's fixed Huffman codes (RFC 1951 §3.2.6) in one final block.
//
// Rendered pictures are mostly flat background and smooth shading, which PNG's row filters turn
// into runs and repeats that LZ77 alone removes; dynamic Huffman codes would take a further ~15%
// off, which the pictures vcm writes do not need.
#include "render/zlib_stream.h"

#include <algorithm>
#include <array>

namespace vcm::detail {
namespace {

constexpr std::size_t kWindowSize = 32768;  // deflate's largest distance
constexpr std::size_t kMinMatch = 3;
constexpr std::size_t kMaxMatch = 258;
constexpr int kHashBits = 15;
constexpr int kMaxChainSteps = 64;  // candidates tried per position: zlib's level-6 order

// RFC 1951 §3.2.5: length codes 257..285 and distance codes 0..29, their base values and extra bits.
constexpr std::array<std::uint16_t, 29> kLengthBase{3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                    31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> kLengthExtraBits{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                        2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<std::uint16_t, 30> kDistanceBase{1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                                      33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                                      1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<std::uint8_t, 30> kDistanceExtraBits{0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                                          6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

/// Packs bits least-significant first, as deflate requires.
class BitWriter {
 public:
  explicit BitWriter(std::vector<std::uint8_t>& out) : out_(out) {}

  /// The low `count` (<= 16) bits of `bits`, first bit first.
  void put(std::uint32_t bits, int count) {
    buffer_ |= bits << filled_;
    filled_ += count;
    while (filled_ >= 8) {
      out_.push_back(static_cast<std::uint8_t>(buffer_ & 0xffu));
      buffer_ >>= 8;
      filled_ -= 8;
    }
  }

  /// A Huffman code: deflate stores those most-significant bit first.
  void put_code(std::uint32_t code, int length) {
    std::uint32_t reversed = 0;
    for (int bit = 0; bit < length; ++bit) reversed |= ((code >> bit) & 1u) << (length - 1 - bit);
    put(reversed, length);
  }

  void flush() {
    if (filled_ > 0) out_.push_back(static_cast<std::uint8_t>(buffer_ & 0xffu));
    buffer_ = 0;
    filled_ = 0;
  }

 private:
  std::vector<std::uint8_t>& out_;
  std::uint32_t buffer_ = 0;
  int filled_ = 0;
};

// §3.2.6: the fixed literal/length code.
void put_literal_or_length_symbol(BitWriter& bits, int symbol) {
  if (symbol < 144) bits.put_code(0x30 + symbol, 8);
  else if (symbol < 256) bits.put_code(0x190 + (symbol - 144), 9);
  else if (symbol < 280) bits.put_code(symbol - 256, 7);
  else bits.put_code(0xc0 + (symbol - 280), 8);
}

void put_match(BitWriter& bits, std::size_t length, std::size_t distance) {
  const auto length_code = static_cast<int>(std::upper_bound(kLengthBase.begin(), kLengthBase.end(), length) - kLengthBase.begin()) - 1;
  put_literal_or_length_symbol(bits, 257 + length_code);
  bits.put(static_cast<std::uint32_t>(length - kLengthBase[length_code]), kLengthExtraBits[length_code]);
  const auto distance_code =
      static_cast<int>(std::upper_bound(kDistanceBase.begin(), kDistanceBase.end(), distance) - kDistanceBase.begin()) - 1;
  bits.put_code(static_cast<std::uint32_t>(distance_code), 5);  // fixed distance codes: 5 bits each
  bits.put(static_cast<std::uint32_t>(distance - kDistanceBase[distance_code]), kDistanceExtraBits[distance_code]);
}

struct Match {
  std::size_t length = 0;
  std::size_t distance = 0;
};

/// Hash chains over the window: for each position, the previous position with the same hash of
/// its next three bytes.
class MatchFinder {
 public:
  explicit MatchFinder(std::span<const std::uint8_t> data)
      : data_(data), head_(std::size_t{1} << kHashBits, -1), previous_(kWindowSize, -1) {}

  /// Makes every position before `position` available as a match source.
  void insert_until(std::size_t position) {
    for (; next_insert_ < position && next_insert_ + kMinMatch <= data_.size(); ++next_insert_) {
      const std::uint32_t hash = hash_at(next_insert_);
      previous_[next_insert_ % kWindowSize] = head_[hash];
      head_[hash] = static_cast<std::int64_t>(next_insert_);
    }
  }

  /// The longest earlier match of the bytes at `position` within the window (length 0: none).
  [[nodiscard]] Match longest_match(std::size_t position) const {
    Match best;
    if (position + kMinMatch > data_.size()) return best;
    const std::size_t limit = std::min(kMaxMatch, data_.size() - position);
    std::int64_t candidate = head_[hash_at(position)];
    for (int step = 0; step < kMaxChainSteps && candidate >= 0; ++step) {
      const auto source = static_cast<std::size_t>(candidate);
      if (position - source > kWindowSize) break;
      if (data_[source + best.length] == data_[position + best.length]) {  // cannot beat best otherwise
        std::size_t length = 0;
        while (length < limit && data_[source + length] == data_[position + length]) ++length;
        if (length > best.length) best = {length, position - source};
        if (length == limit) break;
      }
      // A slot that a newer position overwrote links forwards, not back: the chain ends there.
      const std::int64_t next = previous_[source % kWindowSize];
      if (next >= candidate) break;
      candidate = next;
    }
    if (best.length < kMinMatch) best = {};
    return best;
  }

 private:
  [[nodiscard]] std::uint32_t hash_at(std::size_t position) const {
    const std::uint32_t key = (std::uint32_t{data_[position]} << 16) | (std::uint32_t{data_[position + 1]} << 8) | data_[position + 2];
    return (key * 2654435761u) >> (32 - kHashBits);
  }

  std::span<const std::uint8_t> data_;
  std::vector<std::int64_t> head_;      //!< per hash: the latest position, -1 = none
  std::vector<std::int64_t> previous_;  //!< per position mod the window: the previous one with its hash
  std::size_t next_insert_ = 0;
};

void put_u32_big_endian(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

}  // namespace

std::uint32_t adler32(std::span<const std::uint8_t> data) {
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t byte : data) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  return (b << 16) | a;
}

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
  crc = ~crc;
  for (const std::uint8_t byte : data) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out{0x78, 0x9c};  // deflate, 32 KiB window, default level; (0x789c % 31) == 0
  BitWriter bits(out);
  bits.put(1, 1);  // BFINAL: the only block
  bits.put(1, 2);  // BTYPE 01: fixed Huffman codes
  MatchFinder finder(data);
  std::size_t position = 0;
  while (position < data.size()) {
    finder.insert_until(position);
    Match match = finder.longest_match(position);
    // Lazy matching: a longer match one byte on is worth a literal first.
    if (match.length >= kMinMatch && match.length < kMaxMatch && position + 1 < data.size()) {
      finder.insert_until(position + 1);
      const Match later = finder.longest_match(position + 1);
      if (later.length > match.length) {
        put_literal_or_length_symbol(bits, data[position]);
        ++position;
        match = later;
      }
    }
    if (match.length >= kMinMatch) {
      put_match(bits, match.length, match.distance);
      position += match.length;
    } else {
      put_literal_or_length_symbol(bits, data[position]);
      ++position;
    }
  }
  put_literal_or_length_symbol(bits, 256);  // end of block
  bits.flush();
  put_u32_big_endian(out, adler32(data));
  return out;
}

}  // namespace vcm::detail
