// ptn-pretrain's options: the curriculum and batches in effect, checks, and the JSON a
// checkpoint stores them in.
#include "trainer/pretrain/options.h"

#include <gtest/gtest.h>

namespace ptn::test {
namespace {

using pretrain::PretrainOptions;

TEST(PretrainOptions, DefaultsFollowTheViews) {
  PretrainOptions o;
  o.steps = {5};
  EXPECT_EQ(o.stages(), (std::vector<std::uint32_t>{1, 2, 4, 8, 12, 16}));
  EXPECT_EQ(o.stage_batches(), (std::vector<std::uint32_t>{32, 32, 8, 4, 3, 2}));
  EXPECT_EQ(o.stage_steps(), std::vector<std::uint64_t>(6, 5));
  o.views = "narrow";
  EXPECT_EQ(o.stages(), (std::vector<std::uint32_t>{1, 2, 4, 7}));
  EXPECT_EQ(o.stage_batches(), (std::vector<std::uint32_t>{32, 32, 8, 4}));
  EXPECT_EQ(pretrain::preset_batches("original"), (std::vector<std::uint32_t>{32, 32, 32, 32, 16, 8}));
  EXPECT_TRUE(pretrain::preset_batches("bogus").empty());
}

TEST(PretrainOptions, ChecksAndRoundTripsThroughJson) {
  PretrainOptions o;
  o.data = "d";
  o.f_dim = 4;
  o.curriculum = {1, 3};
  o.batches = {5, 2};
  o.steps = {7, 9};
  o.lr = 2e-5f;
  o.views = "0,1,2";
  o.validate();
  const PretrainOptions back = PretrainOptions::from_json(o.to_json());
  EXPECT_EQ(back.to_json(), o.to_json());
  EXPECT_EQ(back.stage_steps(), (std::vector<std::uint64_t>{7, 9}));
  for (auto bad :
       {std::vector<std::uint32_t>{2, 2}, std::vector<std::uint32_t>{0, 1}, std::vector<std::uint32_t>{1, 65}}) {
    PretrainOptions b = o;
    b.curriculum = bad;
    EXPECT_THROW(b.validate(), std::invalid_argument);
  }
  PretrainOptions b = o;
  b.batches = {5};
  EXPECT_THROW(b.validate(), std::invalid_argument);
  b = o;
  b.lr_first = 0;
  EXPECT_THROW(b.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ptn::test
