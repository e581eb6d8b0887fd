// resize_image, to_rgb, fit_square.
#include <gtest/gtest.h>

#include "trainer/data/error.h"
#include "trainer/data/render/image_ops.h"

namespace ptn::data {
namespace {

Image row(std::vector<std::uint8_t> values) {
  Image img(static_cast<std::uint32_t>(values.size()), 1, 1);
  img.pixels = std::move(values);
  return img;
}

TEST(ImageOps, ShrinkingAveragesAreas) {
  Image img(4, 4, 1);
  for (std::uint32_t i = 0; i < 16; ++i) img.pixels[i] = static_cast<std::uint8_t>(i * 10);
  const Image half = resize_image(img, 2, 2);
  // Block means: (0 + 10 + 40 + 50) / 4 = 25, then 45, 105, 125 (exact).
  EXPECT_EQ(half.pixels, (std::vector<std::uint8_t>{25, 45, 105, 125}));
  // 3 -> 2: output 0 covers [0, 1.5]: (0 + 0.5 * 90) / 1.5 = 30; output 1: (45 + 180) / 1.5 = 150.
  EXPECT_EQ(resize_image(row({0, 90, 180}), 2, 1).pixels, (std::vector<std::uint8_t>{30, 150}));
}

TEST(ImageOps, GrowingIsBilinearWithAlignedCentres) {
  // Output centres at input -0.25 (clamped), 0.25, 0.75, 1.25 (clamped).
  EXPECT_EQ(resize_image(row({0, 100}), 4, 1).pixels, (std::vector<std::uint8_t>{0, 25, 75, 100}));
  // Same size is the identity; channels are kept.
  Image rgb(3, 2, 3);
  for (std::size_t i = 0; i < rgb.pixels.size(); ++i) rgb.pixels[i] = static_cast<std::uint8_t>(i * 13);
  const Image same = resize_image(rgb, 3, 2);
  EXPECT_EQ(same.pixels, rgb.pixels);
  EXPECT_EQ(resize_image(rgb, 6, 1).channels, 3u);
  // A constant image stays constant, up and down.
  const Image flat(7, 5, 3, 77);
  for (auto v : resize_image(flat, 3, 11).pixels) ASSERT_EQ(v, 77);
  EXPECT_THROW(resize_image(flat, 0, 4), DataError);
  EXPECT_THROW(resize_image(Image(), 4, 4), DataError);
}

TEST(ImageOps, ToRgb) {
  Image grey = row({0, 128, 255});
  EXPECT_EQ(to_rgb(grey).pixels, (std::vector<std::uint8_t>{0, 0, 0, 128, 128, 128, 255, 255, 255}));
  Image rgba(2, 1, 4);
  rgba.pixels = {10, 20, 30, 255, 0, 0, 0, 0};  // opaque, then transparent
  EXPECT_EQ(to_rgb(rgba).pixels, (std::vector<std::uint8_t>{10, 20, 30, 255, 255, 255}));
}

// Bounding box of pixels darker than 128: {top, bottom, left, right} margins.
std::array<int, 4> margins(const Image& img) {
  int r0 = int(img.height), r1 = -1, c0 = int(img.width), c1 = -1;
  for (std::uint32_t r = 0; r < img.height; ++r)
    for (std::uint32_t c = 0; c < img.width; ++c)
      if (img.at(r, c)[0] < 128)
        r0 = std::min(r0, int(r)), r1 = std::max(r1, int(r)), c0 = std::min(c0, int(c)), c1 = std::max(c1, int(c));
  return {r0, int(img.height) - 1 - r1, c0, int(img.width) - 1 - c1};
}

TEST(ImageOps, FitSquareCentresAnOffCentreBlob) {
  Image img(100, 60, 3, 255);
  for (std::uint32_t r = 5; r < 15; ++r)  // 20 wide, 10 tall, near the top right
    for (std::uint32_t c = 70; c < 90; ++c) img.at(r, c)[0] = img.at(r, c)[1] = img.at(r, c)[2] = 0;
  const Image sq = fit_square(img, 64, 0.9);
  ASSERT_EQ(sq.width, 64u);
  ASSERT_EQ(sq.height, 64u);
  ASSERT_EQ(sq.channels, 3u);
  const auto [top, bottom, left, right] = margins(sq);
  // 0.9 * 64 = 57.6 -> 58 wide, 29 tall; centred to within one pixel.
  EXPECT_EQ(64 - left - right, 58);
  EXPECT_EQ(64 - top - bottom, 29);
  EXPECT_LE(std::abs(left - right), 1);
  EXPECT_LE(std::abs(top - bottom), 1);
  EXPECT_EQ(sq.at(0, 0)[0], 255);
  EXPECT_EQ(sq.at(32, 32)[0], 0);
  // The default fill: 0.75 * 64 = 48.
  const auto d = margins(fit_square(img, 64));
  EXPECT_EQ(64 - d[2] - d[3], 48);
  // Grey input, tall content, fill 1: the content spans the height.
  Image tall(30, 30, 1, 255);
  for (std::uint32_t r = 2; r < 12; ++r) *tall.at(r, 3) = 0;  // a 1 x 10 line
  const auto m = margins(fit_square(tall, 20, 1.0));
  EXPECT_EQ(m[0] + m[1], 0);
  EXPECT_LE(std::abs(m[2] - m[3]), 1);
  // All white stays white.
  for (auto v : fit_square(Image(5, 5, 3, 255), 8).pixels) ASSERT_EQ(v, 255);
  EXPECT_THROW(fit_square(img, 0), DataError);
  EXPECT_THROW(fit_square(img, 64, 1.5), DataError);
}

}  // namespace
}  // namespace ptn::data
