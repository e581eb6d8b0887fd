// contact_sheet and draw_text.
#include <gtest/gtest.h>

#include "trainer/data/error.h"
#include "trainer/data/render/sheet.h"

namespace ptn::data {
namespace {

std::array<std::uint8_t, 3> rgb_at(const Image& img, std::uint32_t r, std::uint32_t c) {
  return {img.at(r, c)[0], img.at(r, c)[1], img.at(r, c)[2]};
}

TEST(Sheet, LaysTilesOutInRowsWithGaps) {
  std::vector<Image> tiles;
  tiles.emplace_back(16, 16, 1, 0);  // black grey tile
  Image red(32, 32, 3);
  for (std::size_t i = 0; i < red.pixels.size(); i += 3) red.pixels[i] = 255;
  tiles.push_back(red);              // shrunk to 16
  tiles.emplace_back();              // a blank cell
  tiles.emplace_back(8, 8, 3, 100);  // grown to 16
  tiles.emplace_back(32, 16, 1, 0);  // letterboxed: 16 x 8 on white
  const Image sheet = contact_sheet(tiles, 3, 16);
  ASSERT_EQ(sheet.channels, 3u);
  ASSERT_EQ(sheet.width, 2u + 3 * 18);
  ASSERT_EQ(sheet.height, 2u + 2 * 18);
  using P = std::array<std::uint8_t, 3>;
  EXPECT_EQ(rgb_at(sheet, 0, 0), (P{160, 160, 160}));            // border gap
  EXPECT_EQ(rgb_at(sheet, 2, 2), (P{0, 0, 0}));                  // tile 0, first pixel
  EXPECT_EQ(rgb_at(sheet, 17, 17), (P{0, 0, 0}));                // tile 0, last pixel
  EXPECT_EQ(rgb_at(sheet, 18, 18), (P{160, 160, 160}));          // gap after it
  EXPECT_EQ(rgb_at(sheet, 10, 20 + 8), (P{255, 0, 0}));          // tile 1
  EXPECT_EQ(rgb_at(sheet, 10, 38 + 8), (P{160, 160, 160}));      // blank cell 2
  EXPECT_EQ(rgb_at(sheet, 20 + 8, 2 + 8), (P{100, 100, 100}));   // tile 3, row 1
  EXPECT_EQ(rgb_at(sheet, 20 + 1, 20 + 8), (P{255, 255, 255}));  // tile 4: white letterbox above
  EXPECT_EQ(rgb_at(sheet, 20 + 8, 20 + 8), (P{0, 0, 0}));        // and the content in the middle
}

TEST(Sheet, LabelsGoUnderTheirTiles) {
  std::vector<Image> tiles(2, Image(20, 20, 3, 255));
  const Image sheet = contact_sheet(tiles, 2, 40, {"chair", ""});
  const std::uint32_t label = text_line_height() + 2;
  ASSERT_EQ(sheet.height, 2 + 40 + label + 2);
  int dark_under_first = 0, dark_elsewhere = 0;
  for (std::uint32_t r = 0; r < sheet.height; ++r)
    for (std::uint32_t c = 0; c < sheet.width; ++c) {
      const bool dark = sheet.at(r, c)[0] < 50;
      const bool strip = r >= 42 && r < 42 + label && c >= 2 && c < 42;
      (strip ? dark_under_first : dark_elsewhere) += dark;
    }
  EXPECT_GT(dark_under_first, 20);
  EXPECT_EQ(dark_elsewhere, 0);
  EXPECT_THROW(contact_sheet({}, 2, 16), DataError);
  EXPECT_THROW(contact_sheet(tiles, 0, 16), DataError);
}

TEST(Sheet, DrawTextStaysInItsLineAndClips) {
  Image img(60, 20, 3, 255);
  draw_text(img, 3, 4, "Ag", {0, 0, 255});
  std::uint32_t r0 = 99, r1 = 0, c0 = 99, c1 = 0, count = 0;
  for (std::uint32_t r = 0; r < img.height; ++r)
    for (std::uint32_t c = 0; c < img.width; ++c)
      if (img.at(r, c)[0] == 0) {
        EXPECT_EQ(img.at(r, c)[2], 255);
        ++count, r0 = std::min(r0, r), r1 = std::max(r1, r), c0 = std::min(c0, c), c1 = std::max(c1, c);
      }
  EXPECT_GT(count, 10u);
  EXPECT_GE(r0, 4u);
  EXPECT_LT(r1, 4 + text_line_height());
  EXPECT_GE(c0, 3u);
  EXPECT_LT(c1, 3u + 14);  // two characters of at most 7 pixels
  // Scaled text is larger; out-of-range bytes and positions neither crash nor draw outside.
  Image big(60, 40, 1, 255);
  const char odd[] = "\x01\xff\n\x7f long text running off";  // its NUL is one more odd byte
  draw_text(big, -5, -3, std::string(odd, sizeof odd), {0, 0, 0}, 2);
  draw_text(big, 1000, 1000, "x", {0, 0, 0});
  int dark = 0;
  for (auto v : big.pixels) dark += v == 0;
  EXPECT_GT(dark, 50);
}

}  // namespace
}  // namespace ptn::data
