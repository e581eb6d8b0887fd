// The evaluation's sums and what ptn-eval writes from them.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "trainer/infer/error.h"
#include "trainer/infer/figure.h"
#include "trainer/infer/report.h"
#include "trainer/infer/tally.h"

namespace ptn::infer {
namespace {

IouTally example() {
  IouTally t({{"model", "m"}, {"nn", "n"}}, 2, {"chair", "table", "lamp"});
  t.add(0, 0, 0, 0.5);
  t.add(0, 1, 0, 0.25);
  t.add(0, 0, 1, 1.0);
  t.add(1, 0, 0, 0.0);
  t.add(1, 1, 0, 0.5);
  t.add(1, 0, 1, 0.25);
  return t;
}

const std::vector<nn::View> kViews{{0, 30}, {90, 30}};

TEST(Tally, MeansOverallPerViewAndPerCategory) {
  const IouTally t = example();
  EXPECT_DOUBLE_EQ(t.mean(0), 1.75 / 3);
  EXPECT_DOUBLE_EQ(t.view_mean(0, 0), 0.75);
  EXPECT_DOUBLE_EQ(t.view_mean(1, 1), 0.5);
  EXPECT_DOUBLE_EQ(t.category_mean(0, 0), 0.375);
  EXPECT_EQ(t.category_count(1, 1), 1u);
  EXPECT_TRUE(std::isnan(t.category_mean(0, 2)));  // no lamps
  IouTally u = example();
  EXPECT_THROW(u.add(2, 0, 0, 1), InferError);
  EXPECT_THROW(u.add(0, 2, 0, 1), InferError);
  EXPECT_THROW(u.add(0, 0, 3, 1), InferError);
}

TEST(Report, CsvTableAndJson) {
  const IouTally t = example();
  EXPECT_EQ(view_csv(t, kViews), "view,azimuth,model,nn\n0,0.00,0.750000,0.125000\n1,90.00,0.250000,0.500000\n");
  const std::string table = iou_table(t);
  EXPECT_NE(table.find("chair"), std::string::npos) << table;
  EXPECT_NE(table.find("0.5833"), std::string::npos) << table;  // the model's mean
  EXPECT_EQ(table.find("lamp"), std::string::npos) << table;    // no instances, no column
  const std::string md = iou_markdown(t);
  EXPECT_NE(md.find("| method | mean IoU | chair |"), std::string::npos) << md;
  EXPECT_NE(md.find("| model | 0.5833 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- `nn`: n"), std::string::npos) << md;

  const nlohmann::json j =
      nlohmann::json::parse(eval_json(t, kViews, EvalInfo{"c", "d", "test", 2, 2, 3, 6, 0.5f, {"c"}, "e", {0, 3}}));
  EXPECT_EQ(j["inputs"], 3);
  EXPECT_EQ(j["checkpoints"], nlohmann::json::array({"c"}));
  EXPECT_EQ(j["baselines_from"], "e");
  EXPECT_EQ(j["nn_views"], nlohmann::json::array({0, 3}));
  EXPECT_DOUBLE_EQ(j["methods"]["model"]["mean_iou"].get<double>(), 1.75 / 3);
  EXPECT_DOUBLE_EQ(j["methods"]["nn"]["per_category"]["chair"]["mean_iou"].get<double>(), 0.25);
  EXPECT_FALSE(j["methods"]["nn"]["per_category"].contains("lamp"));
  EXPECT_DOUBLE_EQ(j["methods"]["model"]["per_view"][1]["azimuth"].get<double>(), 90.0);
  EXPECT_EQ(j["methods"]["nn"]["description"], "n");
}

TEST(Report, PlotIsDeterministic) {
  const data::Image a = view_plot(example(), kViews), b = view_plot(example(), kViews);
  EXPECT_EQ(a.width, 640u);
  EXPECT_EQ(a.channels, 3u);
  EXPECT_EQ(a.pixels, b.pixels);
}

}  // namespace
}  // namespace ptn::infer

namespace ptn::infer {
namespace {

TEST(Figure, InputBesideTwoRendersOfThePrediction) {
  std::vector<float> volume(32 * 32 * 32, 0.0f);
  for (std::uint32_t d = 8; d < 24; ++d)
    for (std::uint32_t h = 8; h < 24; ++h)
      for (std::uint32_t w = 8; w < 24; ++w) volume[(d * 32 + h) * 32 + w] = 0.9f;
  const data::Image input(64, 64, 3, 255);
  const data::Image fig = prediction_figure(input, volume, 64);
  ASSERT_EQ(fig.channels, 3u);
  EXPECT_GT(fig.width, 3u * 64u);
  // Each render tile's centre shows the cube (not white); the input tile's centre is white.
  const std::uint32_t row = 2 + 32;
  EXPECT_EQ(fig.at(row, 2 + 32)[0], 255);
  for (std::uint32_t tile = 1; tile < 3; ++tile) EXPECT_LT(fig.at(row, 2 + tile * 66 + 32)[0], 250) << tile;
  EXPECT_EQ(figure_views().size(), 2u);
}

TEST(Figure, ComparisonHasARowPerObjectAndTwoRendersPerVolume) {
  std::vector<float> cube(32 * 32 * 32, 0.0f), empty(32 * 32 * 32, 0.0f);
  for (std::uint32_t d = 8; d < 24; ++d)
    for (std::uint32_t h = 8; h < 24; ++h)
      for (std::uint32_t w = 8; w < 24; ++w) cube[(d * 32 + h) * 32 + w] = 0.9f;
  const data::Image input(64, 64, 3, 255);
  const std::vector<FigureRow> rows{{input, cube, {cube, empty}}, {input, empty, {empty, cube}}};
  const data::Image fig = comparison_figure(rows, {"proj", "vol"}, 64);
  // 7 columns (input, truth and two models, each from two views) and 2 rows of 64-pixel tiles.
  EXPECT_GT(fig.width, 7u * 64u);
  EXPECT_LT(fig.width, 8u * 64u);
  EXPECT_GT(fig.height, 2u * 64u);
  EXPECT_LT(fig.height, 3u * 64u);
  // The cube shows where it was given (row 0: truth and proj; row 1: vol), white elsewhere.
  const std::uint32_t pitch = (fig.width - 2) / 7;
  auto centre = [&](std::uint32_t row, std::uint32_t column) {
    return fig.at(2 + row * ((fig.height - 2) / 2) + 32, 2 + column * pitch + 32)[0];
  };
  for (std::uint32_t c : {1u, 2u, 3u, 4u}) EXPECT_LT(centre(0, c), 250) << c;
  for (std::uint32_t c : {5u, 6u}) EXPECT_EQ(centre(0, c), 255) << c;
  for (std::uint32_t c : {1u, 2u, 3u, 4u}) EXPECT_EQ(centre(1, c), 255) << c;
  for (std::uint32_t c : {5u, 6u}) EXPECT_LT(centre(1, c), 250) << c;
  EXPECT_THROW(comparison_figure(rows, {"proj"}, 64), InferError);
  EXPECT_THROW(comparison_figure({}, {"proj"}, 64), InferError);
}

}  // namespace
}  // namespace ptn::infer
