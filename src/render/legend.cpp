// src/render/legend.cpp — legend layouts, in units of the text scale so that they grow with the
// picture (render/legend.h).
#include "render/legend.h"

#include "vcm/render/color_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace vcm::detail {
namespace {

constexpr Rgb kTextColor{20, 20, 20};
constexpr Rgb kFrameColor{90, 90, 90};
constexpr int kMargin = 8;       // from the image's edge, in font pixels
constexpr int kBarWidth = 12;    // font pixels
constexpr int kLabelGap = 5;     // between the bar and its numbers (tick included)
constexpr int kTitleGap = 5;     // between the numbers and the title
constexpr double kBarHeightFraction = 0.55;  // of the image's height

struct ScalarLegendLayout {
  std::array<std::string, 3> numbers;  //!< beside the bar, top to bottom: high, middle, low
  int numbers_width = 0;               //!< the widest of them, pixels
  bool title_upwards = false;          //!< the title beside the numbers, reading upwards (it is wider than bar and numbers)
  int width = 0;                       //!< of the whole legend, margins included
};

ScalarLegendLayout scalar_legend_layout(std::string_view name, double low, double high, int scale) {
  ScalarLegendLayout layout;
  double middle = 0.5 * (low + high);
  if (std::abs(middle) < 1e-3 * (high - low)) middle = 0.0;  // "0", not "-0.000336", for a symmetric range
  layout.numbers = {legend_number(high), legend_number(middle), legend_number(low)};
  for (const std::string& number : layout.numbers) layout.numbers_width = std::max(layout.numbers_width, text_width(number, scale));
  const int content = (kBarWidth + kLabelGap) * scale + layout.numbers_width;
  layout.title_upwards = text_width(name, scale) > content;
  layout.width = 2 * kMargin * scale + content + (layout.title_upwards ? (kTitleGap + kGlyphHeight) * scale : 0);
  return layout;
}

}  // namespace

int legend_text_scale(int width, int height) {
  const int side = std::min(width, height);
  return side < 300 ? 1 : 1 + side / 300;
}

std::string legend_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

int scalar_legend_width(std::string_view name, double low, double high, int scale) {
  return scalar_legend_layout(name, low, high, scale).width;
}

void draw_scalar_legend(Image& image, std::string_view name, double low, double high, int scale) {
  const ScalarLegendLayout layout = scalar_legend_layout(name, low, high, scale);
  const int bar_x = image.width() - layout.width + kMargin * scale;
  const int bar_width = kBarWidth * scale;
  const int bar_height = std::max(2, static_cast<int>(kBarHeightFraction * image.height()));
  const int bar_top = (image.height() - bar_height) / 2;
  for (int row = 0; row < bar_height; ++row)
    fill_rectangle(image, bar_x, bar_top + row, bar_width, 1, viridis(1.0 - static_cast<double>(row) / (bar_height - 1)));
  // The frame lies outside the bar, so that its first and last rows stay exactly viridis(1) and viridis(0).
  draw_line(image, bar_x - 1, bar_top - 1, bar_x + bar_width, bar_top - 1, kFrameColor);
  draw_line(image, bar_x - 1, bar_top + bar_height, bar_x + bar_width, bar_top + bar_height, kFrameColor);
  draw_line(image, bar_x - 1, bar_top - 1, bar_x - 1, bar_top + bar_height, kFrameColor);
  draw_line(image, bar_x + bar_width, bar_top - 1, bar_x + bar_width, bar_top + bar_height, kFrameColor);
  const int glyph_middle = (kGlyphHeight - 1) * scale / 2;
  for (int k = 0; k < 3; ++k) {
    const int y = bar_top + (bar_height - 1) * k / 2;
    fill_rectangle(image, bar_x + bar_width, y - (scale - 1) / 2, 3 * scale, scale, kFrameColor);  // tick
    draw_text(image, bar_x + bar_width + kLabelGap * scale, y - glyph_middle, layout.numbers[k], kTextColor, scale);
  }
  if (layout.title_upwards) {
    const int title_x = bar_x + (kBarWidth + kLabelGap + kTitleGap) * scale + layout.numbers_width;
    const int title_bottom = bar_top + (bar_height + text_width(name, scale)) / 2;  // centred on the bar
    draw_text_upwards(image, title_x, std::min(image.height() - 1, title_bottom), name, kTextColor, scale);
  } else {
    draw_text(image, bar_x, bar_top - (kGlyphHeight + 6) * scale, name, kTextColor, scale);
  }
}

void draw_swatch_legend(Image& image, const std::vector<LegendEntry>& entries, int scale) {
  const int swatch = 7 * scale;
  int y = kMargin * scale;
  for (const LegendEntry& entry : entries) {
    const int x = kMargin * scale;
    fill_rectangle(image, x - 1, y - 1, swatch + 2, swatch + 2, kFrameColor);
    fill_rectangle(image, x, y, swatch, swatch, entry.color);
    draw_text(image, x + swatch + 4 * scale, y, entry.text, kTextColor, scale);
    y += (kGlyphHeight + 4) * scale;
  }
}

void draw_title(Image& image, std::string_view text, int scale) {
  draw_text(image, kMargin * scale, kMargin * scale, text, kTextColor, scale);
}

}  // namespace vcm::detail
