// Training batches' input views: a partial-view run (--views) draws its inputs from its
// views only, and a full-view run draws exactly what it drew before inputs were restricted.
#include "trainer/run/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace ptn::test {
namespace {

TEST(DrawSamples, InputViewsComeFromTheRunsViews) {
  data::Rng rng(7);
  const std::vector<std::uint32_t> views{0, 3, 6, 9, 12, 15, 18, 21};  // sparse: every 45 degrees
  std::set<std::uint32_t> seen, objects;
  for (const run::Sample& s : run::draw_samples(rng, 50, views, 4000)) {
    EXPECT_TRUE(std::count(views.begin(), views.end(), s.view)) << s.view;
    EXPECT_LT(s.record, 50u);
    seen.insert(s.view);
    objects.insert(s.record);
  }
  EXPECT_EQ(seen.size(), views.size());
  EXPECT_EQ(objects.size(), 50u);
}

TEST(DrawSamples, AllViewsDrawAsAPlainDrawOfTheViewIndex) {
  data::Rng a(11), b(11);
  std::vector<std::uint32_t> all(24);
  for (std::uint32_t k = 0; k < 24; ++k) all[k] = k;
  for (const run::Sample& s : run::draw_samples(a, 400, all, 500)) {
    EXPECT_EQ(s.record, b.below(400));
    EXPECT_EQ(s.view, b.below(24));
  }
}

TEST(DrawSamples, NothingToDrawFromIsAnError) {
  data::Rng rng(1);
  EXPECT_THROW(run::draw_samples(rng, 10, {}, 2), std::invalid_argument);
  const std::vector<std::uint32_t> one{0};
  EXPECT_THROW(run::draw_samples(rng, 0, one, 2), std::invalid_argument);
}

}  // namespace
}  // namespace ptn::test
