#include "trainer/export/plot.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "tests/data/temp_dir.h"
#include "trainer/data/render/image_io.h"
#include "trainer/export/error.h"

namespace ptn::out {
namespace {

constexpr Rgb kRed{214, 39, 40}, kBlue{31, 119, 180};

bool near_colour(const data::Image& img, int col, int row, Rgb rgb, int tolerance = 12) {
  if (col < 0 || row < 0 || col >= int(img.width) || row >= int(img.height)) return false;
  const std::uint8_t* p = img.at(std::uint32_t(row), std::uint32_t(col));
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - int(rgb[std::size_t(k)])) > tolerance) return false;
  return true;
}

// Whether a pixel of (about) this colour is within one pixel of the data point's place.
bool colour_at(const data::Image& img, const PlotLayout& l, double x, double y, Rgb rgb) {
  const int c = int(std::lround(l.column(x))), r = int(std::lround(l.row(y)));
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc)
      if (near_colour(img, c + dc, r + dr, rgb)) return true;
  return false;
}

PlotSpec iou_spec() {
  PlotSpec spec;
  spec.title = "IoU against azimuth";
  spec.x_label = "azimuth (degrees)";
  spec.y_label = "IoU";
  spec.y_min = 0, spec.y_max = 1;
  PlotSeries a{"PTN-Proj", {}, kBlue, true}, b{"PTN-Comb", {}, kRed, false};
  for (int k = 0; k < 24; ++k) {
    const double az = 15.0 * k;
    a.points.push_back({az, 0.5 + 0.1 * std::cos(az * M_PI / 90)});
    b.points.push_back({az, 0.55 + 0.08 * std::sin(az * M_PI / 180)});
  }
  spec.series = {a, b};
  return spec;
}

PlotSpec loss_spec() {
  PlotSpec spec;
  spec.title = "Training loss";
  spec.x_label = "step";
  spec.y_label = "loss";
  spec.log_y = true;
  spec.width = 720, spec.height = 420;
  PlotSeries train{"train", {}, series_color(0)}, val{"validation", {}, series_color(1), true};
  for (int i = 0; i <= 200; ++i) {
    const double step = i * 50;
    train.points.push_back({step, 2.0 * std::exp(-step / 2500) + 0.04 + 0.02 * std::sin(i * 1.7)});
    if (i % 20 == 0) val.points.push_back({step, 2.1 * std::exp(-step / 2800) + 0.07});
  }
  train.points[120].y = std::nan("");  // a diverged step
  spec.series = {train, val};
  return spec;
}

TEST(Plot, LayoutPadsFreeEndsAndKeepsFixedOnes) {
  const PlotLayout l = plot_layout(iou_spec());
  EXPECT_DOUBLE_EQ(l.x_lo, -0.04 * 345);  // the data's 0 .. 345 and a 4% margin
  EXPECT_DOUBLE_EQ(l.x_hi, 1.04 * 345);
  EXPECT_DOUBLE_EQ(l.y_lo, 0);
  EXPECT_DOUBLE_EQ(l.y_hi, 1);
  EXPECT_DOUBLE_EQ(l.x_ticks.step, 50);
  EXPECT_EQ(l.x_ticks.values.size(), 8u);
  EXPECT_EQ(l.y_ticks.values.front(), 0);
  EXPECT_NEAR(l.y_ticks.values.back(), 1, 1e-12);
  EXPECT_DOUBLE_EQ(l.x_ticks.values.front(), 0);
  EXPECT_DOUBLE_EQ(l.x_ticks.values.back(), 350);
  EXPECT_DOUBLE_EQ(l.column(l.x_lo), l.left);
  EXPECT_DOUBLE_EQ(l.column(l.x_hi), l.right);
  EXPECT_DOUBLE_EQ(l.row(0), l.bottom);
  EXPECT_DOUBLE_EQ(l.row(1), l.top);
  EXPECT_GT(l.left, 20);
  EXPECT_LT(l.right, 640);
}

TEST(Plot, SeriesColoursAppearWhereTheirPointsMap) {
  const PlotSpec spec = iou_spec();
  const data::Image img = line_plot(spec);
  ASSERT_EQ(img.width, 640u);
  ASSERT_EQ(img.height, 400u);
  ASSERT_EQ(img.channels, 3u);
  const PlotLayout l = plot_layout(spec);
  for (const auto& s : spec.series) {
    int found = 0;
    for (const auto& p : s.points) found += colour_at(img, l, p.x, p.y, s.color);
    EXPECT_GE(found, 22) << s.name;  // where the other curve crosses over, it may hide a point
  }
  // Away from both curves, the plot area is background or grid.
  EXPECT_FALSE(colour_at(img, l, 100, 0.1, kRed));
  EXPECT_FALSE(colour_at(img, l, 100, 0.1, kBlue));
  // The legend's frame is drawn.
  int frame = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 3) frame += img.pixels[i] == 170 && img.pixels[i + 1] == 170;
  EXPECT_GT(frame, 100);
}

TEST(Plot, NonFinitePointsAreSkippedAndBreakTheLine) {
  PlotSpec spec;
  PlotSeries s{"s", {{0, 0}, {1, std::nan("")}, {2, 0}, {3, INFINITY}, {4, 1}, {5, 1}}, kRed};
  spec.series = {s};
  const PlotLayout l = plot_layout(spec);
  EXPECT_DOUBLE_EQ(l.y_lo, -0.04);
  EXPECT_DOUBLE_EQ(l.y_hi, 1.04);  // the infinity does not stretch the axis
  const data::Image img = line_plot(spec);
  EXPECT_TRUE(colour_at(img, l, 0, 0, kRed));  // lone points are dots
  EXPECT_TRUE(colour_at(img, l, 2, 0, kRed));
  EXPECT_FALSE(colour_at(img, l, 1, 0, kRed));  // not joined across the NaN
  EXPECT_FALSE(colour_at(img, l, 3, 0.5, kRed));
  EXPECT_TRUE(colour_at(img, l, 4.5, 1, kRed));  // a real segment
}

TEST(Plot, LogAxisSkipsNonPositiveValues) {
  PlotSpec spec;
  spec.log_y = true;
  spec.series = {PlotSeries{"", {{0, 0.01}, {1, 0}, {2, -3}, {3, 1}, {4, 10}}, kBlue}};
  const PlotLayout l = plot_layout(spec);
  EXPECT_NEAR(l.y_lo, 0.01 / std::pow(10.0, 0.12), 1e-12);  // 4% of three decades beyond the data
  EXPECT_NEAR(l.y_hi, 10 * std::pow(10.0, 0.12), 1e-12);
  EXPECT_EQ(l.y_ticks.values.size(), 4u);                          // 0.01, 0.1, 1, 10
  EXPECT_NEAR(l.row(1) - l.row(0.1), l.row(10) - l.row(1), 1e-9);  // decades evenly spaced
  const data::Image img = line_plot(spec);
  EXPECT_TRUE(colour_at(img, l, 3.5, std::sqrt(10.0), kBlue));  // straight in log space
  EXPECT_TRUE(colour_at(img, l, 0, 0.01, kBlue));
  EXPECT_FALSE(colour_at(img, l, 1.5, 0.1, kBlue));
}

TEST(Plot, DegenerateSeriesDoNotCrash) {
  const std::vector<std::vector<PlotSeries>> cases = {
      {},
      {PlotSeries{"empty", {}, kRed}},
      {PlotSeries{"one", {{3, 7}}, kRed}},
      {PlotSeries{"constant", {{0, 2}, {1, 2}, {2, 2}}, kRed}},
      {PlotSeries{"zero", {{5, 0}, {5, 0}}, kRed}},
      {PlotSeries{"nan", {{std::nan(""), 1}, {2, std::nan("")}}, kRed}},
      {PlotSeries{"huge", {{-1e300, 1e300}, {1e300, -1e300}, {0, 1e-300}}, kRed}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    PlotSpec spec;
    spec.series = cases[i];
    const auto start = std::chrono::steady_clock::now();
    const data::Image img = line_plot(spec);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2)) << i;
    EXPECT_EQ(img.pixels.size(), 640u * 400 * 3) << i;
    spec.log_y = true;
    EXPECT_NO_THROW(line_plot(spec)) << i;
  }
  PlotSpec one;
  one.series = {PlotSeries{"one", {{3, 7}}, kRed}};
  const PlotLayout l = plot_layout(one);
  EXPECT_LT(l.x_lo, 3);
  EXPECT_GT(l.x_hi, 3);
  EXPECT_TRUE(colour_at(line_plot(one), l, 3, 7, kRed));
  PlotSpec flat;
  flat.series = {PlotSeries{"", {{0, 2}, {10, 2}}, kRed}};
  const PlotLayout lf = plot_layout(flat);
  EXPECT_LT(lf.y_lo, 2);
  EXPECT_GT(lf.y_hi, 2);
  EXPECT_TRUE(colour_at(line_plot(flat), lf, 5, 2, kRed));
}

TEST(Plot, SameSpecSameBytes) {
  const data::TempDir dir("ptn_plot");
  const PlotSpec spec = loss_spec();
  const data::Image a = line_plot(spec), b = line_plot(spec);
  EXPECT_EQ(a.pixels, b.pixels);
  data::write_png(dir.path / "a.png", a);
  data::write_png(dir.path / "b.png", b);
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(dir.path / "a.png"), bytes(dir.path / "b.png"));
  const data::Image back = data::read_image(dir.path / "a.png");
  EXPECT_EQ(back.pixels, a.pixels);
}

TEST(Plot, WritesExamplesThatReadBack) {
  // Set PTN_PLOT_EXAMPLES to a folder to keep them for a look.
  const data::TempDir dir("ptn_plot_examples");
  const char* keep = std::getenv("PTN_PLOT_EXAMPLES");
  const std::filesystem::path out = keep ? std::filesystem::path(keep) : dir.path;
  const PlotSpec loss = loss_spec(), iou = iou_spec();
  data::write_png(out / "loss.png", line_plot(loss));
  data::write_png(out / "iou.png", line_plot(iou));
  EXPECT_EQ(data::read_image(out / "loss.png").width, 720u);
  EXPECT_EQ(data::read_image(out / "iou.png").height, 400u);
  // The loss curve's points show where they map, except the NaN.
  const data::Image img = line_plot(loss);
  const PlotLayout l = plot_layout(loss);
  EXPECT_GT(l.y_lo, 0);
  int found = 0;
  for (const auto& p : loss.series[0].points)
    found += std::isfinite(p.y) && colour_at(img, l, p.x, p.y, series_color(0));
  EXPECT_GE(found, 190);
}

TEST(Plot, RejectsBadSpecsWithOneLine) {
  PlotSpec small;
  small.width = 100;
  EXPECT_THROW(plot_layout(small), ExportError);
  PlotSpec empty_range;
  empty_range.y_min = 1, empty_range.y_max = 1;
  EXPECT_THROW(line_plot(empty_range), ExportError);
  PlotSpec log_zero;
  log_zero.log_y = true, log_zero.y_min = 0;
  EXPECT_THROW(line_plot(log_zero), ExportError);
  PlotSpec nan_end;
  nan_end.x_max = std::nan("");
  EXPECT_THROW(line_plot(nan_end), ExportError);
  PlotSpec scale;
  scale.text_scale = 9;
  EXPECT_THROW(line_plot(scale), ExportError);
  PlotSpec width;
  width.line_width = 0;
  EXPECT_THROW(line_plot(width), ExportError);
  // One fixed end against the data: the free end still leaves a range.
  PlotSpec half;
  half.y_min = 5;
  half.series = {PlotSeries{"", {{0, 1}, {1, 2}}, kRed}};
  const PlotLayout l = plot_layout(half);
  EXPECT_DOUBLE_EQ(l.y_lo, 5);
  EXPECT_GT(l.y_hi, 5);
}

}  // namespace
}  // namespace ptn::out
