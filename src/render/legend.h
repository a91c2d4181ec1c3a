// src/render/legend.h — the legends that vcm::render draws over its picture: a viridis bar with
// the field's name and range for scalar fields, a title for labels, colour swatches with point
// counts for features. In: the final image and what to say; out: pixels drawn on it.
#pragma once

#include "vcm/render/image.h"

#include <string>
#include <string_view>
#include <vector>

namespace vcm::detail {

/// The text scale for an image: 1 below 300 pixels on the smaller side, 2 up to 599, then +1 per
/// 300, so that the 5×7 font stays readable when the picture is shown at its width.
[[nodiscard]] int legend_text_scale(int width, int height);

/// A value as the legend prints it: printf's %.3g.
[[nodiscard]] std::string legend_number(double value);

/// How many pixels at the image's right the scalar legend takes (the picture is framed left of
/// it): the bar and its numbers, the title beside them when it is wider, and margins.
[[nodiscard]] int scalar_legend_width(std::string_view name, double low, double high, int scale);

/// The bar (viridis, high at the top, exactly viridis(1) on its top row and viridis(0) on its
/// bottom row) with ticks and numbers at low, the middle (0 when within 0.1% of the range of it)
/// and high, and `name` above them, or beside them reading upwards (as a plot's axis title) when
/// it is wider than bar and numbers; in the rightmost scalar_legend_width() pixels.
void draw_scalar_legend(Image& image, std::string_view name, double low, double high, int scale);

/// One line of a swatch legend: a square of `color`, then `text`.
struct LegendEntry {
  Rgb color;
  std::string text;
};

/// A column of swatches at the top left.
void draw_swatch_legend(Image& image, const std::vector<LegendEntry>& entries, int scale);

/// One line of text at the top left.
void draw_title(Image& image, std::string_view text, int scale);

}  // namespace vcm::detail
