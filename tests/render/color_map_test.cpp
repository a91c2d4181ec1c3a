// tests/render/color_map_test.cpp — viridis and the categorical palette (src/render/color_map.cpp).
#include "vcm/render/color_map.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

double luminance(vcm::Rgb color) { return 0.2126 * color[0] + 0.7152 * color[1] + 0.0722 * color[2]; }

double distance(vcm::Rgb a, vcm::Rgb b) {
  return std::sqrt(std::pow(a[0] - b[0], 2.0) + std::pow(a[1] - b[1], 2.0) + std::pow(a[2] - b[2], 2.0));
}

TEST(RenderColorMap, ViridisEndpointsAndClamping) {
  EXPECT_EQ(vcm::viridis(0.0), (vcm::Rgb{68, 1, 84}));      // #440154, matplotlib's first entry
  EXPECT_EQ(vcm::viridis(1.0), (vcm::Rgb{253, 231, 37}));   // #fde725, its last
  EXPECT_EQ(vcm::viridis(-3.0), vcm::viridis(0.0));
  EXPECT_EQ(vcm::viridis(7.0), vcm::viridis(1.0));
  EXPECT_EQ(vcm::viridis(std::nan("")), vcm::viridis(0.0));
  EXPECT_EQ(vcm::viridis(0.5), (vcm::Rgb{33, 145, 140}));   // #21918c, its middle
}

TEST(RenderColorMap, ViridisLightnessIncreases) {
  double previous = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const double current = luminance(vcm::viridis(k / 100.0));
    EXPECT_GT(current, previous) << "t = " << k / 100.0;
    previous = current;
  }
}

TEST(RenderColorMap, CategoricalColorsAreDistinct) {
  for (int a = 0; a < vcm::kCategoricalColorCount; ++a) {
    for (int b = a + 1; b < vcm::kCategoricalColorCount; ++b)
      EXPECT_GT(distance(vcm::categorical_color(a), vcm::categorical_color(b)), 40.0) << a << " vs " << b;
    EXPECT_GT(distance(vcm::categorical_color(a), {255, 255, 255}), 40.0) << a << " vs the background";
    EXPECT_EQ(vcm::categorical_color(a + vcm::kCategoricalColorCount), vcm::categorical_color(a));
  }
  EXPECT_EQ(vcm::categorical_color(-1), vcm::categorical_color(vcm::kCategoricalColorCount - 1));
  EXPECT_GT(distance(vcm::kEdgeColor, vcm::kCornerColor), 100.0);
  EXPECT_GT(distance(vcm::kEdgeColor, vcm::kOtherPointColor), 100.0);
  EXPECT_GT(distance(vcm::kCornerColor, vcm::kOtherPointColor), 100.0);
}

}  // namespace
