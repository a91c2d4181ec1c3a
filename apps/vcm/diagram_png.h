// apps/vcm/diagram_png.h — `vcm segment --diagram-plot FILE.png`: the persistence diagram drawn
// as a PNG without any plotting library. x = birth, y = death (both in units of g), the diagonal
// (grey), the line death = birth − τ (blue: peaks below it keep a segment of their own), one red
// dot per peak that dies and one green triangle, under the x axis, per peak that never does;
// tick labels at 0, ¼, ½, ¾ and 1 of the range (3×5-pixel digits, twice the size).
// scripts/plot_persistence_diagram.py draws the same CSV with matplotlib, with titles.
#pragma once

#include "vcm/errors.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace vcm::cli {
namespace detail {

// An RGB raster with the few drawing operations the plot needs.
struct Raster {
  int width, height;
  std::vector<std::uint8_t> pixels;  // row-major RGB
  Raster(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 3, 255) {}
  void set(int x, int y, std::array<std::uint8_t, 3> color) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::copy(color.begin(), color.end(), pixels.begin() + (static_cast<std::size_t>(y) * width + x) * 3);
  }
  void line(double x0, double y0, double x1, double y1, std::array<std::uint8_t, 3> color) {
    const int steps = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int s = 0; s <= steps; ++s)
      set(static_cast<int>(std::lround(x0 + (x1 - x0) * s / steps)), static_cast<int>(std::lround(y0 + (y1 - y0) * s / steps)), color);
  }
  void square(int x, int y, int half, std::array<std::uint8_t, 3> color) {
    for (int dy = -half; dy <= half; ++dy)
      for (int dx = -half; dx <= half; ++dx) set(x + dx, y + dy, color);
  }
  // Text in a 3×5 font scaled by 2: digits, '.', '-', 'e', 'i', 'n', 'f'.
  void text(int x, int y, const std::string& value) {
    static const std::array<std::pair<char, std::array<const char*, 5>>, 16> font{{
        {'0', {"111", "101", "101", "101", "111"}}, {'1', {"010", "110", "010", "010", "111"}},
        {'2', {"111", "001", "111", "100", "111"}}, {'3', {"111", "001", "111", "001", "111"}},
        {'4', {"101", "101", "111", "001", "001"}}, {'5', {"111", "100", "111", "001", "111"}},
        {'6', {"111", "100", "111", "101", "111"}}, {'7', {"111", "001", "010", "010", "010"}},
        {'8', {"111", "101", "111", "101", "111"}}, {'9', {"111", "101", "111", "001", "111"}},
        {'.', {"000", "000", "000", "000", "010"}}, {'-', {"000", "000", "111", "000", "000"}},
        {'e', {"000", "111", "111", "100", "111"}}, {'i', {"010", "000", "010", "010", "010"}},
        {'n', {"000", "110", "101", "101", "101"}}, {'f', {"011", "010", "111", "010", "010"}},
    }};
    for (const char c : value) {
      for (const auto& [glyph, rows] : font)
        if (glyph == c)
          for (int row = 0; row < 5; ++row)
            for (int column = 0; column < 3; ++column)
              if (rows[row][column] == '1')
                for (int dy = 0; dy < 2; ++dy)
                  for (int dx = 0; dx < 2; ++dx) set(x + 2 * column + dx, y + 2 * row + dy, {0, 0, 0});
      x += 8;
    }
  }
};

inline std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline void put_u32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

// PNG (RFC 2083): IHDR, one IDAT holding a zlib stream of stored (uncompressed) deflate blocks,
// IEND. Written to a temporary file in the same folder and renamed, as every vcm output.
inline void write_png(const std::string& path, const Raster& raster) {
  std::vector<std::uint8_t> raw;  // each row: filter byte 0, then RGB
  for (int y = 0; y < raster.height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), raster.pixels.begin() + static_cast<std::size_t>(y) * raster.width * 3,
               raster.pixels.begin() + static_cast<std::size_t>(y + 1) * raster.width * 3);
  }
  std::vector<std::uint8_t> zlib{0x78, 0x01};
  for (std::size_t at = 0; at < raw.size(); at += 65535) {
    const std::size_t size = std::min<std::size_t>(65535, raw.size() - at);
    zlib.push_back(at + size == raw.size() ? 1 : 0);
    zlib.push_back(static_cast<std::uint8_t>(size & 0xff));
    zlib.push_back(static_cast<std::uint8_t>(size >> 8));
    zlib.push_back(static_cast<std::uint8_t>(~size & 0xff));
    zlib.push_back(static_cast<std::uint8_t>((~size >> 8) & 0xff));
    zlib.insert(zlib.end(), raw.begin() + at, raw.begin() + at + size);
  }
  std::uint32_t a = 1, b = 0;  // Adler-32
  for (const std::uint8_t byte : raw) a = (a + byte) % 65521, b = (b + a) % 65521;
  put_u32(zlib, (b << 16) | a);
  std::vector<std::uint8_t> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto chunk = [&png](const char* type, const std::vector<std::uint8_t>& data) {
    put_u32(png, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    put_u32(png, crc32(png.data() + start, png.size() - start));
  };
  std::vector<std::uint8_t> header;
  put_u32(header, static_cast<std::uint32_t>(raster.width));
  put_u32(header, static_cast<std::uint32_t>(raster.height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, no filter method, no interlace
  chunk("IHDR", header);
  chunk("IDAT", zlib);
  chunk("IEND", {});
  const std::string temporary = path + ".tmp-png";
  {
    std::ofstream file(temporary, std::ios::binary);
    file.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (!file.good()) {
      std::filesystem::remove(temporary);
      throw OutputError(path + ": cannot write");
    }
  }
  std::filesystem::rename(temporary, path);
}

inline std::string tick_label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace detail

/// Draws the diagram (births, deaths; death −inf = never dies) with the threshold tau.
inline void write_diagram_png(const std::string& path, const Eigen::VectorXd& births, const Eigen::VectorXd& deaths, double tau) {
  constexpr int kSize = 520, kMargin = 60, kPlot = kSize - 2 * kMargin;
  detail::Raster raster(kSize, kSize);
  double top = 0.0;
  for (Eigen::Index n = 0; n < births.size(); ++n)
    if (std::isfinite(births[n])) top = std::max(top, births[n]);
  if (!(top > 0.0)) top = 1.0;
  const auto px = [&](double value) { return kMargin + value / top * kPlot; };
  const auto py = [&](double value) { return kSize - kMargin - value / top * kPlot; };
  raster.line(px(0), py(0), px(top), py(0), {0, 0, 0});
  raster.line(px(0), py(0), px(0), py(top), {0, 0, 0});
  for (int k = 0; k <= 4; ++k) {
    const double value = top * k / 4.0;
    raster.line(px(value), py(0), px(value), py(0) + 5, {0, 0, 0});
    raster.line(px(0) - 5, py(value), px(0), py(value), {0, 0, 0});
    const std::string label = detail::tick_label(value);
    raster.text(static_cast<int>(px(value)) - 4 * static_cast<int>(label.size()), static_cast<int>(py(0)) + 10, label);
    raster.text(static_cast<int>(px(0)) - 10 - 8 * static_cast<int>(label.size()), static_cast<int>(py(value)) - 5, label);
  }
  raster.line(px(0), py(0), px(top), py(top), {150, 150, 150});
  if (std::isfinite(tau) && tau < top) raster.line(px(tau), py(0), px(top), py(top - tau), {40, 80, 220});
  for (Eigen::Index n = 0; n < births.size(); ++n) {
    const double birth = std::isfinite(births[n]) ? births[n] : top;
    if (std::isfinite(deaths[n])) {
      raster.square(static_cast<int>(std::lround(px(birth))), static_cast<int>(std::lround(py(std::max(deaths[n], 0.0)))), 2, {210, 30, 30});
    } else {  // never dies: a green triangle under the axis
      const int x = static_cast<int>(std::lround(px(birth))), y = static_cast<int>(py(0)) + 34;
      for (int row = 0; row < 7; ++row) raster.line(x - row, y + row, x + row, y + row, {30, 160, 60});
    }
  }
  detail::write_png(path, raster);
}

}  // namespace vcm::cli
