// tests/render/render_test.cpp — vcm::render (src/render/render.cpp, legend.cpp): the same
// bytes for the same input, the camera's framing (a sphere's outline in pixels), the z-buffer,
// the colourings and their legends, and the option checks.
#include "vcm/render/color_map.h"
#include "vcm/render/png.h"
#include "vcm/render/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

constexpr vcm::Rgb kWhite{255, 255, 255};

// n points spread evenly over the sphere of `radius` about `centre` (the Fibonacci lattice), and
// their outward normals.
vcm::Points fibonacci_sphere(int n, double radius, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  vcm::Points points(n, 3);
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / n, ring = std::sqrt(1.0 - z * z);
    points.row(k) = centre.transpose() + radius * Eigen::RowVector3d(ring * std::cos(golden_angle * k), ring * std::sin(golden_angle * k), z);
  }
  return points;
}

int count_pixels(const vcm::Image& image, auto predicate) {
  int count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) count += predicate(image.pixel(x, y), x, y) ? 1 : 0;
  return count;
}

TEST(Render, SameInputSameBytes) {
  const vcm::Points points = fibonacci_sphere(3000, 1.0);
  vcm::RenderOptions options;
  options.width = 160;
  options.height = 120;
  options.normals = points;  // unit sphere: the position is the normal
  options.coloring = vcm::Coloring::Scalar;
  options.values = points.col(2);
  options.field_name = "z";
  options.hedgehog = true;
  const std::vector<std::uint8_t> first = vcm::encode_png(vcm::render(points, options));
  EXPECT_EQ(first, vcm::encode_png(vcm::render(points, options)));
  options.camera.perspective_fov_degrees = 40.0;
  EXPECT_NE(first, vcm::encode_png(vcm::render(points, options)));
}

// Orthographic and perspective: the bounding sphere's outline has radius 0.45 × min(width, height)
// (90% of the smaller side across); the discs of the points on the outline reach half a disc
// further. The covered area gives the radius within 2 pixels.
TEST(Render, SphereCoversTheFramedDisc) {
  const vcm::Points points = fibonacci_sphere(6000, 2.0, {5.0, -3.0, 1.0});
  for (const double fov : {0.0, 30.0}) {
    SCOPED_TRACE(fov == 0.0 ? "orthographic" : "perspective 30 degrees");
    vcm::RenderOptions options;
    options.width = 260;
    options.height = 200;
    options.point_size = 4.0;
    options.camera.perspective_fov_degrees = fov;
    const vcm::Image image = vcm::render(points, options);
    const int covered = count_pixels(image, [](vcm::Rgb pixel, int, int) { return pixel != kWhite; });
    const double expected = 0.45 * 200 + 0.5 * options.point_size;
    EXPECT_NEAR(std::sqrt(covered / std::numbers::pi), expected, 2.0);
    // centred: the covered pixels' mean position is the image's centre
    double sum_x = 0.0, sum_y = 0.0;
    count_pixels(image, [&](vcm::Rgb pixel, int x, int y) {
      if (pixel != kWhite) sum_x += x + 0.5, sum_y += y + 0.5;
      return false;
    });
    EXPECT_NEAR(sum_x / covered, 130.0, 1.0);
    EXPECT_NEAR(sum_y / covered, 100.0, 1.0);
  }
}

// Two points on the line of sight through the target: the nearer one's colour at the centre,
// whichever comes first in the input.
TEST(Render, ZBufferKeepsTheNearerPoint) {
  const Eigen::Vector3d towards_eye = vcm::RenderCamera{}.view_direction.normalized();
  for (const bool near_first : {true, false}) {
    SCOPED_TRACE(near_first ? "near point first" : "far point first");
    vcm::Points points(2, 3);
    points.row(near_first ? 0 : 1) = 0.5 * towards_eye.transpose();
    points.row(near_first ? 1 : 0) = -0.5 * towards_eye.transpose();
    vcm::RenderOptions options;
    options.width = options.height = 64;
    options.point_size = 20.0;
    options.coloring = vcm::Coloring::Label;
    options.values = Eigen::Vector2d(near_first ? 3 : 7, near_first ? 7 : 3);  // the near point has label 3
    options.legend = false;
    const vcm::Image image = vcm::render(points, options);
    EXPECT_EQ(image.pixel(32, 32), vcm::categorical_color(3));  // flat shading, nearest depth: unshaded
  }
}

TEST(Render, ScalarLegendShowsTheColorMapAndItsRange) {
  const vcm::Points points = fibonacci_sphere(3000, 1.0);
  vcm::RenderOptions options;
  options.width = 400;
  options.height = 300;
  options.coloring = vcm::Coloring::Scalar;
  options.values = points.col(0);
  options.field_name = "x";
  options.range = std::array<double, 2>{-0.5, 0.5};
  const auto legend_pixels = [](const vcm::Image& image, vcm::Rgb color) {
    return count_pixels(image, [&](vcm::Rgb pixel, int x, int) { return x >= 270 && pixel == color; });  // right of the sphere
  };
  const vcm::Image image = vcm::render(points, options);
  EXPECT_GE(legend_pixels(image, vcm::viridis(1.0)), 12);  // the bar's top row, at least
  EXPECT_GE(legend_pixels(image, vcm::viridis(0.0)), 12);  // its bottom row
  EXPECT_GE(legend_pixels(image, vcm::Rgb{20, 20, 20}), 40);  // text: "x", "0.5", "0", "-0.5"
  options.legend = false;
  const vcm::Image bare = vcm::render(points, options);
  EXPECT_EQ(legend_pixels(bare, vcm::Rgb{20, 20, 20}), 0);
  EXPECT_NE(image.rgb(), bare.rgb());
}

// The default range is the 2nd to 98th percentile: one wild value does not flatten the others.
TEST(Render, DefaultRangeIgnoresOutliers) {
  const vcm::Points points = fibonacci_sphere(2000, 1.0);
  vcm::RenderOptions options;
  options.width = 200;
  options.height = 150;
  options.coloring = vcm::Coloring::Scalar;
  options.values = points.col(2);
  options.field_name = "z";
  std::vector<std::string> lines;
  options.log = [&](const std::string& line) { lines.push_back(line); };
  options.values[0] = 1e9;
  static_cast<void>(vcm::render(points, options));
  ASSERT_FALSE(lines.empty());
  double low = 0.0, high = 0.0;
  ASSERT_EQ(std::sscanf(lines[0].c_str(), "colour range [%lf, %lf]", &low, &high), 2) << lines[0];
  EXPECT_NEAR(low, -0.96, 0.005);  // z is uniform on [-1, 1] over the sphere
  EXPECT_NEAR(high, 0.96, 0.005);
}

TEST(Render, FeatureAndLabelColors) {
  const vcm::Points points = fibonacci_sphere(4000, 1.0);
  vcm::RenderOptions options;
  options.width = 200;
  options.height = 150;
  options.coloring = vcm::Coloring::Features;
  options.edge = (points.col(2).array().abs() < 0.1).cast<double>();  // an equatorial band
  options.corner = (points.col(2).array() > 0.95).cast<double>();     // the north cap
  options.legend = false;
  const vcm::Image features = vcm::render(points, options);
  // flat shading with a depth cue darkens by at most 30%: compare hues, not exact values
  const auto reddish = [](vcm::Rgb p, int, int) { return p[0] > 120 && p[0] > 2 * p[1] && p[0] > 2 * p[2]; };
  const auto bluish = [](vcm::Rgb p, int, int) { return p[2] > 120 && p[2] > 2 * p[0] && p[2] > p[1] + 40; };
  EXPECT_GT(count_pixels(features, reddish), 200);
  EXPECT_GT(count_pixels(features, bluish), 50);
  options.coloring = vcm::Coloring::Label;
  options.values = (points.col(0).array() > 0.0).cast<double>();  // two hemispheres: labels 0 and 1
  const vcm::Image labels = vcm::render(points, options);
  const auto near_color = [](vcm::Rgb color) {
    return [color](vcm::Rgb p, int, int) {
      for (const double shade : {1.0, 0.9, 0.8, 0.7})
        if (std::abs(p[0] - shade * color[0]) < 3 && std::abs(p[1] - shade * color[1]) < 3 && std::abs(p[2] - shade * color[2]) < 3) return true;
      return false;
    };
  };
  EXPECT_GT(count_pixels(labels, near_color(vcm::categorical_color(0))), 300);
  EXPECT_GT(count_pixels(labels, near_color(vcm::categorical_color(1))), 300);
}

TEST(Render, RejectsBadOptions) {
  const vcm::Points points = fibonacci_sphere(100, 1.0);
  const auto fails = [&](auto change) {
    vcm::RenderOptions options;
    options.width = 64;
    options.height = 48;
    change(options);
    EXPECT_THROW(static_cast<void>(vcm::render(points, options)), std::invalid_argument);
  };
  fails([](vcm::RenderOptions& o) { o.width = 8; });
  fails([](vcm::RenderOptions& o) { o.camera.view_direction = Eigen::Vector3d::Zero(); });
  fails([](vcm::RenderOptions& o) { o.camera.up = {2.0, 1.6, 1.2}; });  // parallel to the default view
  fails([](vcm::RenderOptions& o) { o.camera.perspective_fov_degrees = 180.0; });
  fails([](vcm::RenderOptions& o) { o.camera.zoom = 0.0; });
  fails([](vcm::RenderOptions& o) { o.hedgehog = true; });
  fails([](vcm::RenderOptions& o) { o.coloring = vcm::Coloring::Scalar; });  // no values
  fails([](vcm::RenderOptions& o) { o.coloring = vcm::Coloring::Features; });
  fails([](vcm::RenderOptions& o) {
    o.coloring = vcm::Coloring::Scalar;
    o.values = Eigen::VectorXd::Zero(100);
    o.range = std::array<double, 2>{1.0, 1.0};
  });
  EXPECT_THROW(static_cast<void>(vcm::render(vcm::Points(0, 3))), std::invalid_argument);
}

}  // namespace
