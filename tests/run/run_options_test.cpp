// ptn-train's options: loss weights from --loss, the view subsets of the paper, presets,
// validation, and the JSON a checkpoint stores them in.
#include <gtest/gtest.h>

#include "trainer/run/options.h"

namespace ptn::run {
namespace {

TEST(TrainOptions, LossNamesGiveThePapersWeights) {
  TrainOptions o;
  o.loss = "proj";
  EXPECT_EQ(o.lambdas(), std::make_pair(1.0f, 0.0f));
  o.loss = "comb";
  EXPECT_EQ(o.lambdas(), std::make_pair(1.0f, 1.0f));
  o.loss = "vol";
  EXPECT_EQ(o.lambdas(), std::make_pair(0.0f, 1.0f));
  o.lambda_proj = 10.0f;  // explicit weights win
  EXPECT_EQ(o.lambdas(), std::make_pair(10.0f, 1.0f));
}

TEST(TrainOptions, ViewSubsetsOfThePaper) {
  TrainOptions o;
  EXPECT_EQ(view_subset(o.views, 24, 15).size(), 24u);
  o.views = "narrow";  // chair-N: 0 .. 105 degrees
  EXPECT_EQ(view_subset(o.views, 24, 15), (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  o.views = "sparse";  // chair-S: every 45 degrees
  EXPECT_EQ(view_subset(o.views, 24, 15), (std::vector<std::uint32_t>{0, 3, 6, 9, 12, 15, 18, 21}));
  o.views = "0,6,12";
  EXPECT_EQ(view_subset(o.views, 24, 15), (std::vector<std::uint32_t>{0, 6, 12}));
  for (const char* bad : {"0,24", "a", "1,,2", ""}) {
    o.views = bad;
    EXPECT_THROW(view_subset(o.views, 24, 15), std::invalid_argument) << bad;
  }
}

TEST(TrainOptions, PresetsValidationAndJson) {
  TrainOptions o;
  EXPECT_TRUE(apply_preset("small", o));
  EXPECT_EQ(o.f_dim, 16u);
  EXPECT_EQ(o.init, "he");
  EXPECT_EQ(o.output_bias, -3.0f);
  EXPECT_TRUE(apply_preset("paper", o));  // the original's recipe, whatever came before
  EXPECT_EQ(o.f_dim, 64u);
  EXPECT_EQ(o.init, "tf");
  EXPECT_EQ(o.output_bias, 0.0f);
  EXPECT_EQ(o.lr, 1e-4f);
  EXPECT_EQ(o.weight_decay, 1e-3f);
  EXPECT_FALSE(apply_preset("huge", o));
  o.validate();
  o.loss = "both";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.loss = "proj";
  o.lambda_proj = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);

  TrainOptions a;
  a.data = "/data/chairs";
  a.views = "sparse";
  a.lr = 3e-4f;
  a.decoupled_decay = true;
  a.minutes = 2.5;
  const TrainOptions b = TrainOptions::from_json(nlohmann::json::parse(a.to_json().dump()));
  EXPECT_EQ(b.to_json(), a.to_json());
  EXPECT_EQ(b.data, a.data);
  EXPECT_EQ(b.lr, a.lr);
}

// Found by tests/fuzz/train_options_fuzz.cpp: a stored number that does not fit its field was
// cast anyway (1e30 into an unsigned int is undefined behaviour; -1 wrapped, 2.5 truncated).
TEST(TrainOptions, JsonNumbersMustFitTheirFields) {
  const nlohmann::json good = TrainOptions{}.to_json();
  const std::pair<const char*, nlohmann::json> cases[] = {
      {"depth_samples", 6.666664666662e15}, {"f_dim", -1}, {"batch", 2.5},    {"steps", "10"}, {"seed", -3},
      {"eval_objects", 4294967296u},        {"lr", 1e300}, {"minutes", true},
  };
  for (const auto& [key, value] : cases) {
    nlohmann::json j = good;
    j[key] = value;
    try {
      TrainOptions::from_json(j);
      ADD_FAILURE() << key << " = " << value.dump() << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(TrainOptions::from_json(good).to_json(), good);
}

}  // namespace
}  // namespace ptn::run
