// src/render/color_map.cpp — the viridis samples and the categorical palette.
#include "vcm/render/color_map.h"

#include <array>
#include <cmath>

namespace vcm {
namespace {

// Viridis at t = k/32, k = 0..32, rounded to 8 bits (sampled from its 256-entry definition).
constexpr std::array<Rgb, 33> kViridisSamples{{
    {68, 1, 84},    {71, 13, 96},   {72, 24, 106},  {72, 35, 116},  {71, 45, 123},  {69, 55, 129},  {66, 64, 134},
    {62, 73, 137},  {59, 82, 139},  {55, 91, 141},  {51, 99, 141},  {47, 107, 142}, {44, 114, 142}, {41, 122, 142},
    {38, 130, 142}, {35, 137, 142}, {33, 145, 140}, {31, 152, 139}, {31, 160, 136}, {34, 167, 133}, {40, 174, 128},
    {50, 182, 122}, {63, 188, 115}, {78, 195, 107}, {94, 201, 98},  {112, 207, 87}, {132, 212, 75}, {152, 216, 62},
    {173, 220, 48}, {194, 223, 35}, {216, 226, 25}, {236, 229, 27}, {253, 231, 37},
}};

// Glasbey's greedy farthest-colour order (color_map.h), computed once offline.
constexpr std::array<Rgb, kCategoricalColorCount> kCategoricalColors{{
    {30, 105, 225},  {240, 135, 30}, {75, 165, 30},  {255, 75, 165}, {0, 225, 195},  {225, 210, 60},  {180, 75, 75},
    {0, 195, 255},   {225, 165, 240}, {135, 105, 30}, {180, 210, 135}, {165, 75, 195}, {255, 180, 135}, {60, 120, 60},
    {90, 120, 180},  {15, 150, 150}, {165, 75, 135}, {0, 240, 150},  {225, 150, 165}, {225, 75, 45},
}};

}  // namespace

Rgb viridis(double t) {
  if (!(t > 0.0)) return kViridisSamples.front();  // also NaN
  if (t >= 1.0) return kViridisSamples.back();
  const double position = t * (kViridisSamples.size() - 1);
  const auto below = static_cast<std::size_t>(position);
  const double fraction = position - static_cast<double>(below);
  Rgb color;
  for (int channel = 0; channel < 3; ++channel) {
    const double low = kViridisSamples[below][channel], high = kViridisSamples[below + 1][channel];
    color[channel] = static_cast<std::uint8_t>(std::lround(low + (high - low) * fraction));
  }
  return color;
}

Rgb categorical_color(std::int64_t label) {
  const std::int64_t index = ((label % kCategoricalColorCount) + kCategoricalColorCount) % kCategoricalColorCount;
  return kCategoricalColors[static_cast<std::size_t>(index)];
}

}  // namespace vcm
