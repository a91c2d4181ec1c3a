// tests/render/png_test.cpp — vcm::encode_png / write_png (src/render/png.cpp, zlib_stream.cpp)
// read back by an independent decoder (tests/render/inflate.h), and the Image's drawing and font
// (src/render/image.cpp).
#include "render/inflate.h"
#include "vcm/errors.h"
#include "vcm/render/image.h"
#include "vcm/render/png.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> file_bytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// Flat areas (long matches), gradients (filters), noise (literals) and text, in one picture.
vcm::Image test_picture(int width, int height) {
  vcm::Image image(width, height, {250, 250, 250});
  std::mt19937 random(42);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (x < width / 3) continue;
      if (x < 2 * width / 3) image.set_pixel(x, y, {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), 128});
      else image.set_pixel(x, y, {static_cast<std::uint8_t>(byte(random)), static_cast<std::uint8_t>(byte(random)), static_cast<std::uint8_t>(byte(random))});
    }
  vcm::draw_text(image, 2, 2, "vcm 0.123", {0, 0, 0}, 2);
  return image;
}

TEST(RenderPng, DecodesToTheSamePixels) {
  for (const auto& [width, height] : {std::pair{1, 1}, {17, 5}, {300, 200}}) {
    SCOPED_TRACE(std::to_string(width) + " x " + std::to_string(height));
    const vcm::Image image = test_picture(width, height);
    const vcm::testing::DecodedPng decoded = vcm::testing::decode_png(vcm::encode_png(image));
    EXPECT_EQ(decoded.width, static_cast<std::uint32_t>(width));
    EXPECT_EQ(decoded.height, static_cast<std::uint32_t>(height));
    EXPECT_EQ(decoded.rgb, image.rgb());
  }
}

TEST(RenderPng, FlatImagesCompress) {
  // 800 × 600 of one colour: 1.44 MB of pixels, 1% of it as PNG (one 258-byte match per ~2 bytes).
  const std::vector<std::uint8_t> png = vcm::encode_png(vcm::Image(800, 600, {255, 255, 255}));
  EXPECT_LT(png.size(), 800u * 600 * 3 / 100);
  EXPECT_EQ(vcm::testing::decode_png(png).rgb, vcm::Image(800, 600, {255, 255, 255}).rgb());
}

TEST(RenderPng, SameImageSameBytes) {
  EXPECT_EQ(vcm::encode_png(test_picture(120, 90)), vcm::encode_png(test_picture(120, 90)));
}

TEST(RenderPng, WritesThroughATemporaryFile) {
  const fs::path folder = fs::temp_directory_path() / ("vcm_png_test_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const vcm::Image image = test_picture(64, 48);
  vcm::write_png((folder / "a.png").string(), image);
  EXPECT_EQ(file_bytes(folder / "a.png"), vcm::encode_png(image));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);  // no temporary left
  try {
    vcm::write_png((folder / "missing" / "a.png").string(), image);
    ADD_FAILURE() << "no OutputError";
  } catch (const vcm::OutputError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot write"), std::string::npos) << error.what();
  }
  fs::remove_all(folder);
}

TEST(RenderImage, TextInkAndWidth) {
  vcm::Image image(100, 30);
  EXPECT_EQ(vcm::text_width("", 2), 0);
  EXPECT_EQ(vcm::text_width("ab", 1), 11);  // 6 + 5
  EXPECT_EQ(vcm::text_width("ab", 2), 22);
  vcm::draw_text(image, 3, 4, "Hg_1", {0, 0, 0}, 2);
  int ink = 0, min_x = 100, max_x = -1, max_y = -1;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (image.pixel(x, y) == vcm::Rgb{0, 0, 0}) ++ink, min_x = std::min(min_x, x), max_x = std::max(max_x, x), max_y = std::max(max_y, y);
  EXPECT_GT(ink, 50);
  EXPECT_EQ(min_x, 3);
  EXPECT_LE(max_x, 3 + vcm::text_width("Hg_1", 2) - 1);
  EXPECT_EQ(max_y, 4 + 2 * vcm::kGlyphHeight - 1);  // the descender row of g and _
  EXPECT_THROW(static_cast<void>(image.pixel(100, 0)), std::out_of_range);
  EXPECT_THROW(vcm::Image(0, 5), std::invalid_argument);
}

TEST(RenderImage, DrawingClipsAtTheBorder) {
  vcm::Image image(10, 10);
  vcm::draw_line(image, -5, 5, 15, 5, {1, 2, 3});
  vcm::fill_rectangle(image, 8, 8, 10, 10, {4, 5, 6});
  for (int x = 0; x < 10; ++x) EXPECT_EQ(image.pixel(x, 5), (vcm::Rgb{1, 2, 3}));
  EXPECT_EQ(image.pixel(9, 9), (vcm::Rgb{4, 5, 6}));
  EXPECT_EQ(image.pixel(7, 7), (vcm::Rgb{255, 255, 255}));
}

}  // namespace
