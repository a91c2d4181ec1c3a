// include/vcm/render/png.h — PNG files from vcm::Image, with no image library: vcm's one PNG
// writer (`vcm render`, `vcm segment --diagram-plot`).
//
// In: an Image (8-bit RGB). Out: a PNG (RFC 2083): the signature, IHDR (8-bit truecolour, no
// interlace), one IDAT, IEND. Each row takes the PNG filter (None, Sub, Up, Average or Paeth)
// whose filtered bytes have the smallest sum of absolute values (libpng's heuristic), and the
// filtered rows are compressed with LZ77 and deflate's fixed Huffman codes. Same image, same
// bytes.
#pragma once

#include "vcm/render/image.h"

#include <cstdint>
#include <string>
#include <vector>

namespace vcm {

/// The PNG file's bytes for `image`.
[[nodiscard]] std::vector<std::uint8_t> encode_png(const Image& image);

/// Writes encode_png(image) to `path` through a temporary file in the same folder
/// ("path.tmp-XXXXXX") that is renamed onto `path` once complete, as every vcm output.
/// @throws vcm::OutputError "path: cannot write (reason)" when the folder is missing or read-only
///         or the write fails; no partial file is left behind.
void write_png(const std::string& path, const Image& image);

}  // namespace vcm
