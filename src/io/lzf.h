// src/io/lzf.h — internal: an LZF decoder for the binary_compressed body of PCD files (not
// installed).
//
// In: a block of LZF data (Marc Lehmann's liblzf format, which PCL's binary_compressed uses) and
// the number of bytes it must expand to. Out: those bytes, or the reason the block is corrupt.
// Written from the format's description; the stream is a sequence of tokens, each led by a
// control byte c:
//   c < 32   literal run: the next c + 1 bytes are copied to the output as they are
//   c >= 32  back-reference: length L = (c >> 5), and when L == 7 the next byte is added to it;
//            then one more byte b; copy L + 2 bytes starting ((c & 0x1f) << 8) + b + 1 bytes
//            before the end of the output so far (the copy may overlap what it writes: a run)
// The decoder checks every read against the end of the input and every write against the end
// of the output, so no input makes it read or write outside the two buffers.
#pragma once

#include <cstddef>
#include <span>
#include <string>

namespace vcm::detail {

/// What lzf_decompress() found.
struct LzfResult {
  bool ok = false;               //!< the input expanded to exactly the output's size
  std::string problem;           //!< when !ok: what is wrong, e.g. "back-reference 40 bytes
                                 //!< back, but only 12 bytes are decoded"
  std::size_t input_offset = 0;  //!< when !ok: offset of the control byte at fault
};

/// Expands LZF data into output, which must be filled exactly.
///
/// @param[in]  compressed  the LZF stream, every byte of it is used
/// @param[out] output      receives the expanded bytes; its size is the size expected
/// @return ok, or the first problem: a token that runs past the end of the input, a literal run
///         or copy that would write past output.size(), a back-reference before the start of the
///         output, or an input that ends before the output is full
[[nodiscard]] LzfResult lzf_decompress(std::span<const unsigned char> compressed,
                                       std::span<unsigned char> output);

/// The most bytes one byte of LZF input can expand to: a 3-byte back-reference copies at most
/// 7 + 255 + 2 = 264 bytes. An uncompressed size above compressed size × this cannot be right,
/// whatever the data, which bounds what a reader allocates for a header's claim.
inline constexpr std::size_t lzf_max_expansion = 264 / 3;

}  // namespace vcm::detail
