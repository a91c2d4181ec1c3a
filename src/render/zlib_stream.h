// src/render/zlib_stream.h — a zlib stream (RFC 1950) of one deflate block (RFC 1951) with the
// fixed Huffman codes, for the PNG writer.
//
// In: bytes. Out: a zlib stream that any inflater (zlib, libpng, browsers) decodes to the same
// bytes. LZ77 matches are found with hash chains over the 32 KiB window; the fixed codes (no code
// tables to build or store) keep this short, at some cost in size against zlib's dynamic codes.
// Same input, same output bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vcm::detail {

/// The zlib stream of `data`: header 78 9C, the deflate data, the Adler-32 of `data`.
[[nodiscard]] std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> data);

/// Adler-32 (RFC 1950 §8) of `data`.
[[nodiscard]] std::uint32_t adler32(std::span<const std::uint8_t> data);

/// CRC-32 (ISO 3309, as PNG chunks use it) of `data`, continuing from `crc` (0 to start).
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace vcm::detail
