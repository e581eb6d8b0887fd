// Contact sheets for a person to look at (ptn-data preview): tiles in a grid, with labels.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "trainer/data/image.h"

namespace ptn::data {

struct SheetOptions {
  std::uint32_t gap = 2;          // pixels between tiles and around the sheet
  std::uint8_t background = 160;  // grey, so that white tile backgrounds stand out
  std::uint32_t text_scale = 1;   // label font size: 1 is about 7 pixels per capital
};

// Tiles (grey or RGB, any size; an empty Image leaves its cell blank) row by row,
// `columns` per row, each scaled to fit tile_size x tile_size keeping its aspect. If
// any label is non-empty, labels[i] is written under tile i (clipped to the cell).
Image contact_sheet(const std::vector<Image>& tiles, std::uint32_t columns, std::uint32_t tile_size,
                    const std::vector<std::string>& labels = {}, const SheetOptions& options = {});

// Writes printable ASCII text (other bytes become '?') with its top-left corner at (x, y),
// in stb_easy_font's bitmap font scaled by `scale`, clipped to the image (1 or 3 channels).
void draw_text(Image& image, int x, int y, std::string_view text, std::array<std::uint8_t, 3> rgb,
               std::uint32_t scale = 1);

// Height in pixels of one line of draw_text at `scale`, descenders included.
std::uint32_t text_line_height(std::uint32_t scale = 1);

}  // namespace ptn::data
