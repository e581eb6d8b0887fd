#include "trainer/data/render/sheet.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "trainer/data/error.h"
#include "trainer/data/render/image_ops.h"

namespace ptn::data {
namespace {

constexpr std::size_t kMaxText = 256;                 // characters per label
constexpr std::uint64_t kMaxSheetBytes = 1ull << 28;  // 256 MiB

// stb_easy_font vertices: x, y, z, then 4 colour bytes; four per quad.
struct FontVertex {
  float x, y, z;
  unsigned char color[4];
};
static_assert(sizeof(FontVertex) == 16);

void fill_rect(Image& image, long x0, long y0, long x1, long y1, const std::array<std::uint8_t, 3>& rgb) {
  x0 = std::max(x0, 0L), y0 = std::max(y0, 0L);
  x1 = std::min(x1, long(image.width)), y1 = std::min(y1, long(image.height));
  const auto grey = static_cast<std::uint8_t>((rgb[0] + rgb[1] + rgb[2] + 1) / 3);
  for (long y = y0; y < y1; ++y)
    for (long x = x0; x < x1; ++x) {
      std::uint8_t* p = image.at(static_cast<std::uint32_t>(y), static_cast<std::uint32_t>(x));
      if (image.channels >= 3) {
        std::copy(rgb.begin(), rgb.end(), p);
      } else {
        p[0] = grey;
      }
    }
}

}  // namespace

std::uint32_t text_line_height(std::uint32_t scale) { return 10 * scale; }

void draw_text(Image& image, int x, int y, std::string_view text, std::array<std::uint8_t, 3> rgb,
               std::uint32_t scale) {
  if (image.pixels.size() != std::size_t{image.width} * image.height * image.channels ||
      (image.channels != 1 && image.channels != 3 && image.channels != 4))
    throw DataError("draw_text: invalid image");
  if (scale < 1 || scale > 64) throw DataError("draw_text: scale " + std::to_string(scale) + " is not in 1 .. 64");
  // The font indexes a table by (char - 32): keep to printable ASCII, one line.
  std::string line(text.substr(0, kMaxText));
  for (char& ch : line)
    if (ch < 32 || ch > 126) ch = '?';
  std::vector<FontVertex> quads(line.size() * 40 + 16);  // ~17 vertices per character on average
  const int count = stb_easy_font_print(0, 0, line.data(), nullptr, quads.data(),
                                        static_cast<int>(quads.size() * sizeof(FontVertex)));
  const long s = scale;
  for (int q = 0; q < count; ++q) {
    const FontVertex* v = &quads[std::size_t(q) * 4];
    const float xmin = std::min({v[0].x, v[1].x, v[2].x, v[3].x}), xmax = std::max({v[0].x, v[1].x, v[2].x, v[3].x});
    const float ymin = std::min({v[0].y, v[1].y, v[2].y, v[3].y}), ymax = std::max({v[0].y, v[1].y, v[2].y, v[3].y});
    fill_rect(image, x + s * std::lround(xmin), y + s * std::lround(ymin), x + s * std::lround(xmax),
              y + s * std::lround(ymax), rgb);
  }
}

Image contact_sheet(const std::vector<Image>& tiles, std::uint32_t columns, std::uint32_t tile_size,
                    const std::vector<std::string>& labels, const SheetOptions& options) {
  if (tiles.empty()) throw DataError("contact sheet: no tiles");
  if (columns == 0 || tile_size == 0 || tile_size > 4096 || options.gap > 256)
    throw DataError("contact sheet: columns and tile size must be positive (tile size, gap at most 4096, 256)");
  if (options.text_scale < 1 || options.text_scale > 64) throw DataError("contact sheet: text scale is not in 1 .. 64");
  columns = std::min<std::uint32_t>(columns, static_cast<std::uint32_t>(tiles.size()));
  const bool labelled = std::any_of(labels.begin(), labels.end(), [](const std::string& l) { return !l.empty(); });
  const std::uint32_t label_height = labelled ? text_line_height(options.text_scale) + 2 : 0;
  const std::uint64_t rows = (tiles.size() + columns - 1) / columns;
  const std::uint64_t cell_w = tile_size + options.gap, cell_h = tile_size + label_height + options.gap;
  const std::uint64_t width = options.gap + columns * cell_w, height = options.gap + rows * cell_h;
  if (width * height * 3 > kMaxSheetBytes || width > 65535 || height > 65535)
    throw DataError("contact sheet: " + std::to_string(width) + "x" + std::to_string(height) + " is too large");

  Image sheet(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 3, options.background);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const auto x0 = static_cast<std::uint32_t>(options.gap + (i % columns) * cell_w);
    const auto y0 = static_cast<std::uint32_t>(options.gap + (i / columns) * cell_h);
    const Image& tile = tiles[i];
    if (tile.width > 0 && tile.height > 0) {
      const double scale = double(tile_size) / std::max(tile.width, tile.height);
      const auto w = static_cast<std::uint32_t>(std::clamp(std::lround(tile.width * scale), 1L, long(tile_size)));
      const auto h = static_cast<std::uint32_t>(std::clamp(std::lround(tile.height * scale), 1L, long(tile_size)));
      const Image fitted = resize_image(to_rgb(tile), w, h);
      fill_rect(sheet, x0, y0, x0 + tile_size, y0 + tile_size, {255, 255, 255});  // letterbox on white
      const std::uint32_t left = x0 + (tile_size - w) / 2, top = y0 + (tile_size - h) / 2;
      for (std::uint32_t r = 0; r < h; ++r) std::copy_n(fitted.at(r, 0), std::size_t{w} * 3, sheet.at(top + r, left));
    }
    if (i < labels.size() && !labels[i].empty()) {
      // Drawn on a scratch strip the cell's width, so that long labels stay in their cell.
      Image strip(tile_size, label_height, 3, options.background);
      draw_text(strip, 1, 2, labels[i], {0, 0, 0}, options.text_scale);
      for (std::uint32_t r = 0; r < label_height; ++r)
        std::copy_n(strip.at(r, 0), std::size_t{tile_size} * 3, sheet.at(y0 + tile_size + r, x0));
    }
  }
  return sheet;
}

}  // namespace ptn::data
