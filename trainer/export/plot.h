// Line plots as RGB images (ptn-train's loss curves, ptn-eval's IoU against azimuth), drawn
// with plain rasterisation: axes, grid, 1-2-5 ticks with labels, legend, anti-aliased lines.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trainer/data/image.h"
#include "trainer/export/plot_raster.h"
#include "trainer/export/ticks.h"

namespace ptn::out {

struct PlotPoint {
  double x = 0, y = 0;
};

// One curve. A point that cannot be drawn (NaN, infinite, beyond 1e300, or y <= 0 on a log
// axis) is skipped and breaks the line there; a point with no drawable neighbour is a dot.
struct PlotSeries {
  std::string name;  // legend entry; series without a name are left out of the legend
  std::vector<PlotPoint> points;
  Rgb color{31, 119, 180};
  bool markers = false;  // a dot at every point as well
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_y = false;
  std::uint32_t width = 640, height = 400;  // pixels, 160 .. 4096 each
  // Fixed axis ends; an end left empty comes from the data, 4% of the range beyond it.
  std::optional<double> x_min, x_max, y_min, y_max;
  double line_width = 2;         // pixels, 1 .. 16
  std::uint32_t text_scale = 1;  // draw_text scale of labels (1 .. 4); the title gets twice this
};

// Where line_plot puts things, so that callers and tests can find a data point's pixel.
struct PlotLayout {
  int left = 0, top = 0, right = 0, bottom = 0;   // the plot area's pixel bounds, inclusive
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // the data values at its edges
  bool log_y = false;
  Ticks x_ticks, y_ticks;

  // The column (continuous; pixel c is centred at c) of data value x.
  double column(double x) const;
  // The row (continuous, growing downwards) of data value y.
  double row(double y) const;
};

// Lays the plot out: margins from the labels, axis ranges, and ticks that fit without
// overlapping. ExportError naming the problem for sizes or ranges out of bounds.
PlotLayout plot_layout(const PlotSpec& spec);

// Draws the plot: width x height RGB on white. Deterministic: same spec, same bytes.
data::Image line_plot(const PlotSpec& spec);

// A colour for series i, from a palette of ten that are told apart easily (cycles).
Rgb series_color(std::size_t i);

}  // namespace ptn::out
