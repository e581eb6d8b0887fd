#include "trainer/export/plot.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "trainer/data/render/sheet.h"
#include "trainer/export/error.h"

namespace ptn::out {
namespace {

constexpr double kFar = 1e300;  // coordinates beyond this are not drawn (they would overflow)
constexpr Rgb kWhite{255, 255, 255}, kGrid{228, 228, 228}, kAxis{70, 70, 70}, kText{30, 30, 30},
    kLegendEdge{170, 170, 170};
constexpr int kPad = 10, kTick = 4;

bool drawable_x(double x) { return std::isfinite(x) && std::fabs(x) <= kFar; }
bool drawable_y(double y, bool log) { return std::isfinite(y) && std::fabs(y) <= kFar && (!log || y > 0); }
bool drawable(const PlotPoint& p, bool log) { return drawable_x(p.x) && drawable_y(p.y, log); }

// t in [0, 1] from lo to hi, computed on halves so that spans up to 2e300 do not overflow.
double fraction(double v, double lo, double hi) { return (v / 2 - lo / 2) / (hi / 2 - lo / 2); }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// One axis's range: fixed ends as given, free ends from the data with a margin.
struct Axis {
  double lo = 0, hi = 1;
  bool fixed_lo = false, fixed_hi = false;
};

Axis data_axis(const std::vector<double>& values, std::optional<double> fmin, std::optional<double> fmax, bool log,
               const char* name) {
  for (auto f : {fmin, fmax})
    if (f && (!std::isfinite(*f) || std::fabs(*f) > kFar || (log && *f <= 0)))
      throw ExportError(std::string("plot: fixed ") + name + " end " + fmt(*f) +
                        (log ? " is not a positive finite number (log axis)" : " is not finite"));
  if (fmin && fmax && !(*fmin < *fmax))
    throw ExportError(std::string("plot: fixed ") + name + " range " + fmt(*fmin) + " .. " + fmt(*fmax) + " is empty");
  Axis a;
  a.fixed_lo = fmin.has_value(), a.fixed_hi = fmax.has_value();
  double lo = log ? 1 : 0, hi = log ? 10 : 1;  // an axis without data
  if (!values.empty()) {
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    lo = *mn, hi = *mx;
  }
  if (fmin) lo = *fmin;
  if (fmax) hi = *fmax;
  // A constant (or nearly so, or fixed against the data) range is opened up around its value.
  if (!(hi - lo > 1e-9 * std::max(std::fabs(lo), std::fabs(hi)))) {
    const double v = a.fixed_lo ? lo : hi;
    if (log) {
      if (!a.fixed_lo) lo = v / 2;
      if (!a.fixed_hi) hi = (a.fixed_lo ? lo : v) * 2;
    } else {
      const double pad = std::fabs(v) > 1e-100 ? std::fabs(v) / 10 : 1;
      if (!a.fixed_lo) lo = v - pad;
      if (!a.fixed_hi) hi = (a.fixed_lo ? lo : v) + pad;
    }
  }
  // Free ends get a margin, so that no curve runs along the frame.
  const double margin = 0.04;
  if (log) {
    const double llo = std::log10(lo), lhi = std::log10(hi), pad = margin * (lhi - llo);
    if (!a.fixed_lo) lo = std::pow(10.0, llo - pad);
    if (!a.fixed_hi) hi = std::pow(10.0, lhi + pad);
  } else {
    const double pad = margin * (hi / 2 - lo / 2) * 2;
    if (!a.fixed_lo) lo = std::max(lo - pad, -2 * kFar);
    if (!a.fixed_hi) hi = std::min(hi + pad, 2 * kFar);
  }
  a.lo = lo, a.hi = hi;
  return a;
}

Ticks axis_ticks(const Axis& a, bool log, int max_ticks) {
  return log ? log_ticks(a.lo, a.hi, max_ticks) : linear_ticks(a.lo, a.hi, max_ticks);
}

int widest_label(const Ticks& t, std::uint32_t scale) {
  int w = 0;
  for (double v : t.values) w = std::max(w, text_width(tick_label(v, t), scale));
  return w;
}

}  // namespace

double PlotLayout::column(double x) const { return left + fraction(x, x_lo, x_hi) * (right - left); }

double PlotLayout::row(double y) const {
  const double t = log_y ? fraction(std::log10(y), std::log10(y_lo), std::log10(y_hi)) : fraction(y, y_lo, y_hi);
  return bottom - t * (bottom - top);
}

PlotLayout plot_layout(const PlotSpec& spec) {
  if (spec.width < 160 || spec.width > 4096 || spec.height < 160 || spec.height > 4096)
    throw ExportError("plot: size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                      " is not within 160 .. 4096 pixels a side");
  if (spec.text_scale < 1 || spec.text_scale > 4) throw ExportError("plot: text scale is not in 1 .. 4");
  if (!(spec.line_width >= 1 && spec.line_width <= 16)) throw ExportError("plot: line width is not in 1 .. 16");
  std::vector<double> xs, ys;
  for (const auto& s : spec.series)
    for (const auto& p : s.points)
      if (drawable(p, spec.log_y)) xs.push_back(p.x), ys.push_back(p.y);
  Axis ax = data_axis(xs, spec.x_min, spec.x_max, false, "x");
  Axis ay = data_axis(ys, spec.y_min, spec.y_max, spec.log_y, "y");

  const std::uint32_t s = spec.text_scale;
  const int line = int(data::text_line_height(s));
  PlotLayout l;
  l.log_y = spec.log_y;
  l.top = kPad + (spec.title.empty() ? line / 2 : int(data::text_line_height(2 * s)) + kPad);
  l.bottom = int(spec.height) - 1 - kPad - kTick - 4 - line - (spec.x_label.empty() ? 0 : line + 4);
  const int plot_h = l.bottom - l.top;
  if (plot_h < 32) throw ExportError("plot: " + std::to_string(spec.height) + " pixels is too short for its labels");
  // Rows first: the y labels' width decides the left margin, and so the room for x ticks.
  const Ticks yt = axis_ticks(ay, spec.log_y, std::max(2, plot_h / (3 * line)));
  l.left = kPad + (spec.y_label.empty() ? 0 : line + 4) + widest_label(yt, s) + 4 + kTick;
  Ticks xt;
  int right = 0;
  for (int max_ticks = 12;; --max_ticks) {
    xt = axis_ticks(ax, false, max_ticks);
    // Room for half of the last label past the plot area's right edge.
    const int last = xt.values.empty() ? 0 : text_width(tick_label(xt.values.back(), xt), s);
    right = int(spec.width) - 1 - std::max(kPad + 6, last / 2 + 4);
    const int gap = 3 * int(s) * 4;
    const double spacing = xt.values.size() > 1 ? double(right - l.left) / double(xt.values.size() - 1) : 1e9;
    if (max_ticks == 2 || spacing >= widest_label(xt, s) + gap) break;
  }
  l.right = right;
  if (l.right - l.left < 32)
    throw ExportError("plot: " + std::to_string(spec.width) + " pixels is too narrow for its labels");
  l.x_lo = ax.lo, l.x_hi = ax.hi, l.y_lo = ay.lo, l.y_hi = ay.hi;
  l.x_ticks = xt, l.y_ticks = yt;
  return l;
}

Rgb series_color(std::size_t i) {
  static constexpr Rgb kPalette[10] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                       {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                       {188, 189, 34},  {23, 190, 207}};
  return kPalette[i % 10];
}

data::Image line_plot(const PlotSpec& spec) {
  const PlotLayout l = plot_layout(spec);
  const std::uint32_t s = spec.text_scale;
  const int line = int(data::text_line_height(s));
  data::Image img(spec.width, spec.height, 3, 255);

  // Grid lines under everything.
  for (double v : l.x_ticks.values) {
    const int c = int(std::lround(l.column(v)));
    fill_rect(img, c, l.top, c, l.bottom, kGrid);
  }
  for (double v : l.y_ticks.values) {
    const int r = int(std::lround(l.row(v)));
    fill_rect(img, l.left, r, l.right, r, kGrid);
  }

  // Series, each through its own coverage, over the plot area grown by a stroke (edges stay whole).
  const int grow = int(std::ceil(spec.line_width)) + 1;
  std::vector<Coverage> covers;
  for (const auto& series : spec.series) {
    Coverage cover(l.left - grow, l.top - grow, l.right - l.left + 1 + 2 * grow, l.bottom - l.top + 1 + 2 * grow);
    const auto& pts = series.points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!drawable(pts[i], spec.log_y)) continue;
      const double x = l.column(pts[i].x), y = l.row(pts[i].y);
      const bool prev = i > 0 && drawable(pts[i - 1], spec.log_y);
      const bool next = i + 1 < pts.size() && drawable(pts[i + 1], spec.log_y);
      if (next) cover.segment(x, y, l.column(pts[i + 1].x), l.row(pts[i + 1].y), spec.line_width);
      if (series.markers) {
        cover.disc(x, y, spec.line_width * 1.5);
      } else if (!prev && !next) {
        cover.disc(x, y, spec.line_width);  // a lone point would otherwise not show
      }
    }
    cover.composite(img, series.color);
    covers.push_back(std::move(cover));
  }

  // The axes box, ticks and their labels.
  fill_rect(img, l.left, l.top, l.right, l.top, kAxis);
  fill_rect(img, l.left, l.bottom, l.right, l.bottom, kAxis);
  fill_rect(img, l.left, l.top, l.left, l.bottom, kAxis);
  fill_rect(img, l.right, l.top, l.right, l.bottom, kAxis);
  for (double v : l.x_ticks.values) {
    const int c = int(std::lround(l.column(v)));
    fill_rect(img, c, l.bottom + 1, c, l.bottom + kTick, kAxis);
    const std::string label = tick_label(v, l.x_ticks);
    data::draw_text(img, c - text_width(label, s) / 2, l.bottom + kTick + 4, label, kText, s);
  }
  for (double v : l.y_ticks.values) {
    const int r = int(std::lround(l.row(v)));
    fill_rect(img, l.left - kTick, r, l.left - 1, r, kAxis);
    const std::string label = tick_label(v, l.y_ticks);
    // Capitals and digits fill about 70% of a line; centre those on the tick.
    data::draw_text(img, l.left - kTick - 4 - text_width(label, s), r - (7 * int(s)) / 2, label, kText, s);
  }

  // Legend, in the corner of the plot area where the curves leave the most room.
  std::vector<const PlotSeries*> named;
  int name_w = 0;
  for (const auto& series : spec.series)
    if (!series.name.empty()) named.push_back(&series), name_w = std::max(name_w, text_width(series.name, s));
  if (!named.empty()) {
    const int sample = 20 * int(s), row_h = line + 4, inset = 8;
    const int w = 8 + sample + 6 + name_w + 8, h = 6 + int(named.size()) * row_h + 2;
    const int xs[2] = {l.right - inset - w, l.left + inset}, ys[2] = {l.top + inset, l.bottom - inset - h};
    int bx = xs[0], by = ys[0];
    double best = -1;
    for (int y : ys)
      for (int x : xs) {
        double covered = 0;
        for (const auto& c : covers) covered += c.sum(x, y, x + w, y + h);
        if (best < 0 || covered < best) best = covered, bx = x, by = y;
      }
    fill_rect(img, bx, by, bx + w, by + h, kLegendEdge);
    fill_rect(img, bx + 1, by + 1, bx + w - 1, by + h - 1, kWhite);
    for (std::size_t i = 0; i < named.size(); ++i) {
      const int ty = by + 6 + int(i) * row_h;
      const double cy = ty + 7 * int(s) / 2.0;
      Coverage mark(bx + 1, ty - 4, sample + 16, line + 8);
      mark.segment(bx + 8, cy, bx + 8 + sample, cy, spec.line_width);
      if (named[i]->markers) mark.disc(bx + 8 + sample / 2.0, cy, spec.line_width * 1.5);
      mark.composite(img, named[i]->color);
      data::draw_text(img, bx + 8 + sample + 6, ty, named[i]->name, kText, s);
    }
  }

  // Title and axis labels, centred on the plot area.
  const int mid_x = (l.left + l.right) / 2, mid_y = (l.top + l.bottom) / 2;
  if (!spec.title.empty())
    data::draw_text(img, mid_x - text_width(spec.title, 2 * s) / 2, kPad, spec.title, kText, 2 * s);
  if (!spec.x_label.empty())
    data::draw_text(img, mid_x - text_width(spec.x_label, s) / 2, int(spec.height) - kPad - line, spec.x_label, kText,
                    s);
  if (!spec.y_label.empty()) draw_text_up(img, kPad, mid_y - text_width(spec.y_label, s) / 2, spec.y_label, kText, s);
  return img;
}

}  // namespace ptn::out
