// apps/vcm/diagram_png.h — `vcm segment --diagram-plot FILE.png`: the persistence diagram drawn
// as a PNG without any plotting library. x = birth, y = death (both in units of g), the diagonal
// (grey), the line death = birth − τ (blue: peaks below it keep a segment of their own), one red
// dot per peak that dies and one green triangle, under the x axis, per peak that never does;
// tick labels at 0, ¼, ½, ¾ and 1 of the range (the 5×7 font of vcm/render/image.h, twice the
// size). The raster and the PNG writer are the library's (vcm/render/image.h, png.h), which
// `vcm render` uses too. scripts/plot_persistence_diagram.py draws the same CSV with matplotlib,
// with titles.
#pragma once

#include "vcm/render/image.h"
#include "vcm/render/png.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vcm::cli {
namespace detail {

inline std::string tick_label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

inline void square(Image& image, int x, int y, int half, Rgb color) {
  fill_rectangle(image, x - half, y - half, 2 * half + 1, 2 * half + 1, color);
}

}  // namespace detail

/// Draws the diagram (births, deaths; death −inf = never dies) with the threshold tau.
inline void write_diagram_png(const std::string& path, const Eigen::VectorXd& births, const Eigen::VectorXd& deaths, double tau) {
  constexpr int kSize = 520, kBottomMargin = 60, kTopMargin = 30, kRightMargin = 30, kTextScale = 2;
  constexpr Rgb kBlack{0, 0, 0};
  double top = 0.0;
  for (Eigen::Index n = 0; n < births.size(); ++n)
    if (std::isfinite(births[n])) top = std::max(top, births[n]);
  if (!(top > 0.0)) top = 1.0;
  // The left margin fits the widest y label.
  int widest_label = 0;
  for (int k = 0; k <= 4; ++k) widest_label = std::max(widest_label, text_width(detail::tick_label(top * k / 4.0), kTextScale));
  const int left_margin = std::max(60, widest_label + 20);
  const double plot_width = kSize - left_margin - kRightMargin, plot_height = kSize - kTopMargin - kBottomMargin;
  const auto px = [&](double value) { return left_margin + value / top * plot_width; };
  const auto py = [&](double value) { return kSize - kBottomMargin - value / top * plot_height; };
  Image image(kSize, kSize);
  draw_line(image, px(0), py(0), px(top), py(0), kBlack);
  draw_line(image, px(0), py(0), px(0), py(top), kBlack);
  const int glyph_middle = (kGlyphHeight - 1) * kTextScale / 2;
  for (int k = 0; k <= 4; ++k) {
    const double value = top * k / 4.0;
    draw_line(image, px(value), py(0), px(value), py(0) + 5, kBlack);
    draw_line(image, px(0) - 5, py(value), px(0), py(value), kBlack);
    const std::string label = detail::tick_label(value);
    const int width = text_width(label, kTextScale);
    draw_text(image, static_cast<int>(px(value)) - width / 2, static_cast<int>(py(0)) + 10, label, kBlack, kTextScale);
    draw_text(image, static_cast<int>(px(0)) - 10 - width, static_cast<int>(py(value)) - glyph_middle, label, kBlack, kTextScale);
  }
  draw_line(image, px(0), py(0), px(top), py(top), {150, 150, 150});
  if (std::isfinite(tau) && tau < top) draw_line(image, px(tau), py(0), px(top), py(top - tau), {40, 80, 220});
  for (Eigen::Index n = 0; n < births.size(); ++n) {
    const double birth = std::isfinite(births[n]) ? births[n] : top;
    if (std::isfinite(deaths[n])) {
      detail::square(image, static_cast<int>(std::lround(px(birth))), static_cast<int>(std::lround(py(std::max(deaths[n], 0.0)))), 2,
                     {210, 30, 30});
    } else {  // never dies: a green triangle under the axis
      const int x = static_cast<int>(std::lround(px(birth))), y = static_cast<int>(py(0)) + 34;
      for (int row = 0; row < 7; ++row) draw_line(image, x - row, y + row, x + row, y + row, {30, 160, 60});
    }
  }
  write_png(path, image);
}

}  // namespace vcm::cli
