// Drawing primitives for the plots: anti-aliased strokes through a coverage buffer,
// crisp rectangles, and text measured and rotated on top of draw_text.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "trainer/data/image.h"

namespace ptn::out {

using Rgb = std::array<std::uint8_t, 3>;

// Per-pixel coverage in [0, 1] over a window of an image; strokes take the maximum, so
// where segments of one series meet nothing is drawn twice and joins stay even.
class Coverage {
 public:
  // The window of columns x0 .. x0 + width - 1, rows y0 .. y0 + height - 1.
  Coverage(int x0, int y0, int width, int height);

  // A segment of the given width (pixels) with round caps; pixel (c, r) is centred at (c, r).
  // Clipped to the window first, so far-away endpoints cost nothing.
  void segment(double xa, double ya, double xb, double yb, double width);
  // A filled disc.
  void disc(double x, double y, double radius);
  // The summed coverage of the pixels in a rectangle (inclusive bounds, clipped to the window).
  double sum(int x0, int y0, int x1, int y1) const;
  // Blends `rgb` into an RGB image by coverage.
  void composite(data::Image& image, Rgb rgb) const;

 private:
  void splat(double xa, double ya, double xb, double yb, double radius);
  int x0_, y0_, width_, height_;
  std::vector<float> cover_;
};

// Fills the rectangle of columns x0 .. x1 and rows y0 .. y1 (inclusive, clipped) of an RGB image.
void fill_rect(data::Image& image, int x0, int y0, int x1, int y1, Rgb rgb);

// The width in pixels draw_text gives `text` at `scale` (1 .. 8), measured by drawing it.
int text_width(std::string_view text, std::uint32_t scale);

// draw_text turned 90 degrees counterclockwise (reading upwards), its top-left at (x, y)
// once turned: the text occupies columns x .. x + line height and rows y .. y + width.
void draw_text_up(data::Image& image, int x, int y, std::string_view text, Rgb rgb, std::uint32_t scale);

}  // namespace ptn::out
