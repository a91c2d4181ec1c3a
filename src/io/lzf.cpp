// src/io/lzf.cpp — the LZF decoder of lzf.h: literal runs and back-references, every read and
// write bounds-checked before it happens.
#include "io/lzf.h"

#include <cstring>

namespace vcm::detail {
namespace {

LzfResult failure(std::size_t input_offset, std::string problem) {
  LzfResult result;
  result.problem = std::move(problem);
  result.input_offset = input_offset;
  return result;
}

}  // namespace

LzfResult lzf_decompress(std::span<const unsigned char> compressed,
                         std::span<unsigned char> output) {
  std::size_t in = 0;   // next input byte
  std::size_t out = 0;  // next output byte
  while (in < compressed.size()) {
    const std::size_t token = in;
    const unsigned control = compressed[in++];
    if (control < 32) {
      // Literal run of control + 1 bytes.
      const std::size_t length = control + 1;
      if (length > compressed.size() - in) {
        return failure(token, "literal run of " + std::to_string(length) +
                                  " bytes runs past the end of the compressed data");
      }
      if (length > output.size() - out) {
        return failure(token, "literal run writes past the " + std::to_string(output.size()) +
                                  " bytes announced");
      }
      std::memcpy(output.data() + out, compressed.data() + in, length);
      in += length;
      out += length;
      continue;
    }
    // Back-reference: a 3-bit length (7: one more length byte follows), 13 bits of distance.
    std::size_t length = control >> 5;
    if (length == 7) {
      if (in == compressed.size()) {
        return failure(token, "back-reference cut off by the end of the compressed data");
      }
      length += compressed[in++];
    }
    length += 2;
    if (in == compressed.size()) {
      return failure(token, "back-reference cut off by the end of the compressed data");
    }
    const std::size_t distance = ((std::size_t{control} & 0x1f) << 8) + compressed[in++] + 1;
    if (distance > out) {
      return failure(token, "back-reference " + std::to_string(distance) +
                                " bytes back, but only " + std::to_string(out) +
                                " bytes are decoded");
    }
    if (length > output.size() - out) {
      return failure(token, "back-reference writes past the " + std::to_string(output.size()) +
                                " bytes announced");
    }
    // Byte by byte: when distance < length the copy reads what it has just written (a run).
    for (std::size_t from = out - distance, end = out + length; out < end;) {
      output[out++] = output[from++];
    }
  }
  if (out != output.size()) {
    return failure(in, "the compressed data expands to " + std::to_string(out) +
                           " bytes, not the " + std::to_string(output.size()) + " announced");
  }
  LzfResult result;
  result.ok = true;
  return result;
}

}  // namespace vcm::detail
