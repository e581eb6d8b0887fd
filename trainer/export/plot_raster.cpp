#include "trainer/export/plot_raster.h"

#include <algorithm>
#include <cmath>

#include "trainer/data/render/sheet.h"
#include "trainer/export/error.h"

namespace ptn::out {
namespace {

// Liang-Barsky: clips the segment to [lo, hi] in both axes; false if nothing is left.
bool clip(double& xa, double& ya, double& xb, double& yb, double xlo, double ylo, double xhi, double yhi) {
  double t0 = 0, t1 = 1;
  const double dx = xb - xa, dy = yb - ya;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {xa - xlo, xhi - xa, ya - ylo, yhi - ya};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    if (t0 > t1) return false;
  }
  const double xs = xa, ys = ya;
  xa = xs + t0 * dx, ya = ys + t0 * dy, xb = xs + t1 * dx, yb = ys + t1 * dy;
  return true;
}

// The longest text draw_text writes (it truncates), and the widest glyph advance at scale 1.
constexpr std::size_t kMaxChars = 256;
constexpr int kGlyphMax = 8;

// Text drawn into a grey mask, white on black, wide enough for any glyphs.
data::Image text_mask(std::string_view text, std::uint32_t scale) {
  if (scale < 1 || scale > 8) throw ExportError("plot: text scale " + std::to_string(scale) + " is not in 1 .. 8");
  const std::size_t chars = std::min(text.size(), kMaxChars);
  data::Image mask(static_cast<std::uint32_t>((chars + 1) * kGlyphMax * scale), data::text_line_height(scale), 1);
  data::draw_text(mask, 0, 0, text, {255, 255, 255}, scale);
  return mask;
}

}  // namespace

Coverage::Coverage(int x0, int y0, int width, int height)
    : x0_(x0),
      y0_(y0),
      width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      cover_(std::size_t(width_) * std::size_t(height_), 0.0f) {}

void Coverage::segment(double xa, double ya, double xb, double yb, double width) {
  if (!std::isfinite(xa) || !std::isfinite(ya) || !std::isfinite(xb) || !std::isfinite(yb)) return;
  const double r = width / 2;
  // Clip to the window grown by the stroke's radius, so only pixels near it are visited.
  const double m = r + 1;
  if (!clip(xa, ya, xb, yb, x0_ - m, y0_ - m, x0_ + width_ - 1 + m, y0_ + height_ - 1 + m)) return;
  splat(xa, ya, xb, yb, r);
}

void Coverage::disc(double x, double y, double radius) {
  if (!(std::fabs(x) < 1e7 && std::fabs(y) < 1e7)) return;  // far off (or NaN): nothing in the window
  splat(x, y, x, y, radius);
}

void Coverage::splat(double xa, double ya, double xb, double yb, double r) {
  const int c0 = std::max(x0_, int(std::floor(std::min(xa, xb) - r - 1)));
  const int c1 = std::min(x0_ + width_ - 1, int(std::ceil(std::max(xa, xb) + r + 1)));
  const int r0 = std::max(y0_, int(std::floor(std::min(ya, yb) - r - 1)));
  const int r1 = std::min(y0_ + height_ - 1, int(std::ceil(std::max(ya, yb) + r + 1)));
  const double dx = xb - xa, dy = yb - ya, len2 = dx * dx + dy * dy;
  for (int row = r0; row <= r1; ++row)
    for (int col = c0; col <= c1; ++col) {
      // Distance from the pixel centre to the segment; coverage falls off over one pixel.
      double t = len2 > 0 ? ((col - xa) * dx + (row - ya) * dy) / len2 : 0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = col - (xa + t * dx), ey = row - (ya + t * dy);
      const double c = std::clamp(r + 0.5 - std::sqrt(ex * ex + ey * ey), 0.0, 1.0);
      float& cell = cover_[std::size_t(row - y0_) * std::size_t(width_) + std::size_t(col - x0_)];
      cell = std::max(cell, static_cast<float>(c));
    }
}

double Coverage::sum(int x0, int y0, int x1, int y1) const {
  double s = 0;
  for (int row = std::max(y0, y0_); row <= std::min(y1, y0_ + height_ - 1); ++row)
    for (int col = std::max(x0, x0_); col <= std::min(x1, x0_ + width_ - 1); ++col)
      s += cover_[std::size_t(row - y0_) * std::size_t(width_) + std::size_t(col - x0_)];
  return s;
}

void Coverage::composite(data::Image& image, Rgb rgb) const {
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col) {
      const float c = cover_[std::size_t(row) * std::size_t(width_) + std::size_t(col)];
      const int x = col + x0_, y = row + y0_;
      if (c <= 0 || x < 0 || y < 0 || x >= int(image.width) || y >= int(image.height)) continue;
      std::uint8_t* p = image.at(std::uint32_t(y), std::uint32_t(x));
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] + (rgb[k] - p[k]) * c));
    }
}

void fill_rect(data::Image& image, int x0, int y0, int x1, int y1, Rgb rgb) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, int(image.width) - 1), y1 = std::min(y1, int(image.height) - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) std::copy(rgb.begin(), rgb.end(), image.at(std::uint32_t(y), std::uint32_t(x)));
}

int text_width(std::string_view text, std::uint32_t scale) {
  const data::Image mask = text_mask(text, scale);
  int width = 0;
  for (std::uint32_t y = 0; y < mask.height; ++y)
    for (std::uint32_t x = 0; x < mask.width; ++x)
      if (mask.at(y, x)[0] != 0) width = std::max(width, int(x) + 1);
  return width;
}

void draw_text_up(data::Image& image, int x, int y, std::string_view text, Rgb rgb, std::uint32_t scale) {
  const data::Image mask = text_mask(text, scale);
  const int w = text_width(text, scale);
  // Mask pixel (row, col) goes to column x + row, row y + (w - 1 - col): a quarter turn left.
  for (std::uint32_t row = 0; row < mask.height; ++row)
    for (int col = 0; col < w; ++col) {
      if (mask.at(row, std::uint32_t(col))[0] == 0) continue;
      const int tx = x + int(row), ty = y + (w - 1 - col);
      if (tx < 0 || ty < 0 || tx >= int(image.width) || ty >= int(image.height)) continue;
      std::copy(rgb.begin(), rgb.end(), image.at(std::uint32_t(ty), std::uint32_t(tx)));
    }
}

}  // namespace ptn::out
