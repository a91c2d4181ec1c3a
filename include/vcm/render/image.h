// include/vcm/render/image.h — an 8-bit RGB raster and the few drawing operations that vcm's
// pictures need: pixels, lines, filled rectangles and text in a 5×7 bitmap font.
//
// In: integer pixel coordinates, x to the right and y downwards from the top-left pixel (0, 0);
// anything drawn outside the image is clipped. Out: the pixels, row-major, 3 bytes (R G B) per
// pixel, top row first: the order a PNG stores them in (vcm/render/png.h writes them).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace vcm {

/// An sRGB colour, 8 bits per channel: {red, green, blue}.
using Rgb = std::array<std::uint8_t, 3>;

/// A width × height RGB raster.
class Image {
 public:
  /// @param[in] width, height  in pixels, both >= 1 (std::invalid_argument otherwise)
  /// @param[in] background     the colour every pixel starts with
  Image(int width, int height, Rgb background = {255, 255, 255});

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

  /// The pixel at (x, y); std::out_of_range outside the image.
  [[nodiscard]] Rgb pixel(int x, int y) const;

  /// Sets the pixel at (x, y); a pixel outside the image is ignored (clipping).
  void set_pixel(int x, int y, Rgb color) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    const std::size_t at = (static_cast<std::size_t>(y) * width_ + x) * 3;
    rgb_[at] = color[0];
    rgb_[at + 1] = color[1];
    rgb_[at + 2] = color[2];
  }

  /// width × height × 3 bytes, row-major, top row first.
  [[nodiscard]] const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> rgb_;
};

/// A one-pixel line from (x0, y0) to (x1, y1), both ends included (pixel centres at integers).
void draw_line(Image& image, double x0, double y0, double x1, double y1, Rgb color);

/// Fills the width × height rectangle whose top-left pixel is (x, y).
void fill_rectangle(Image& image, int x, int y, int width, int height, Rgb color);

/// The 5×7 font: each glyph is 5 pixels wide and 7 tall above the baseline, with one more row
/// below it for descenders (g j p q y , _), and is advanced by 6 pixels; all times `scale`.
inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 8;   //!< 7 rows to the baseline + 1 descender row
inline constexpr int kGlyphAdvance = 6;

/// Draws `text` with its top-left corner at (x, y), each font pixel a scale × scale square.
/// Printable ASCII is drawn: letters, digits and ' ' . , - + _ : ( ) / % = < > [ ] # * ' ! ?;
/// any other byte as '?'.
void draw_text(Image& image, int x, int y, std::string_view text, Rgb color, int scale = 1);

/// Draws `text` turned a quarter turn anticlockwise, reading upwards (as a plot's y-axis title):
/// its baseline's start at (x + 7·scale, y), the glyphs' tops towards −x, from (x, y) upwards.
void draw_text_upwards(Image& image, int x, int y, std::string_view text, Rgb color, int scale = 1);

/// The width in pixels that draw_text() gives `text` (the last glyph's trailing column excluded).
[[nodiscard]] int text_width(std::string_view text, int scale = 1);

}  // namespace vcm
