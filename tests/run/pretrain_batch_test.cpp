// Pre-training batches: the view sequences each view subset admits (wrapping around the
// whole circle, staying within a range of views), a clear error where none exists, and a
// batch filled from a dataset whose every pixel says where it came from.
#include "trainer/run/pretrain_batch.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "nn/rotator_model.h"
#include "trainer/data/dataset/writer.h"

namespace ptn::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint32_t> range(std::uint32_t first, std::uint32_t end, std::uint32_t step = 1) {
  std::vector<std::uint32_t> v;
  for (std::uint32_t k = first; k < end; k += step) v.push_back(k);
  return v;
}

TEST(ViewWalks, WrapAroundTheCircleAndStayWithinARange) {
  const std::vector<nn::View> stored = nn::view_set(24, 30.0, 15.0);
  // All 24 views: every start, both directions, wrapping past 0 degrees.
  const run::ViewWalks all(stored, range(0, 24), 16);
  EXPECT_EQ(all.walks().size(), 48u);
  const auto& down = all.walks()[1];  // start 0, direction -1
  EXPECT_EQ(down.direction, -1);
  EXPECT_EQ(down.views[0], 0u);
  EXPECT_EQ(down.views[1], 23u);
  EXPECT_EQ(down.views[16], 8u);
  // sparse (every 45 degrees): one turn is 45 degrees, still around the circle.
  const run::ViewWalks sparse(stored, range(0, 24, 3), 7);
  EXPECT_EQ(sparse.walks().size(), 16u);
  EXPECT_EQ(sparse.walks()[0].views, (std::vector<std::uint32_t>{0, 3, 6, 9, 12, 15, 18, 21}));
  // narrow (0 .. 105 degrees): sequences stay inside; 7 turns fit from either end only.
  const run::ViewWalks narrow(stored, range(0, 8), 7);
  ASSERT_EQ(narrow.walks().size(), 2u);
  EXPECT_EQ(narrow.walks()[0].views, range(0, 8));
  EXPECT_EQ(narrow.walks()[1].views, (std::vector<std::uint32_t>{7, 6, 5, 4, 3, 2, 1, 0}));
  EXPECT_EQ(run::ViewWalks(stored, range(0, 8), 1).walks().size(), 14u);
}

TEST(ViewWalks, RefuseMoreTurnsThanTheViewsAllow) {
  const std::vector<nn::View> stored = nn::view_set(24, 30.0, 15.0);
  try {
    run::ViewWalks(stored, range(0, 8), 8);
    FAIL() << "8 turns over 8 views in a row";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pre-training with 8 turns needs 9 views in a row; the 8 views allowed give at most 7");
  }
  const std::vector<nn::View> one = nn::view_set(1, 30.0, 15.0);
  EXPECT_THROW(run::ViewWalks(one, {0}, 1), std::invalid_argument);  // a dataset with one view
  EXPECT_THROW(run::ViewWalks(stored, {24}, 1), std::invalid_argument);
}

// A dataset of 2 objects x 6 views whose pixels encode (object, view, channel).
class PretrainBatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "ptn_pretrain_batch_XXXXXX";
    std::string name = dir_.string();
    ASSERT_NE(::mkdtemp(name.data()), nullptr);
    dir_ = name;
    data::DatasetInfo info;
    info.views = nn::view_set(6, 30.0, 60.0);
    info.categories = {"chair"};
    data::DatasetWriter w;
    w.open(dir_ / "train.ptnd", info);
    for (std::uint32_t o = 0; o < 2; ++o) {
      data::DatasetRecord r;
      r.category = "chair";
      r.model_id = o == 0 ? "m0" : "m1";
      r.source = "test";
      r.volume = data::Volume(32);
      for (std::uint32_t v = 0; v < 6; ++v) {
        data::Image im(64, 64, 3);
        for (std::size_t i = 0; i < im.pixels.size(); ++i)
          im.pixels[i] = static_cast<std::uint8_t>(100 * o + 10 * v + i % 3);
        data::Image m(32, 32, 1);
        for (std::uint32_t y = 0; y < 32; ++y)
          for (std::uint32_t x = 0; x < 32; ++x) *m.at(y, x) = static_cast<std::uint8_t>(x < 16 ? 51 * v : 0);
        r.images.push_back(std::move(im));
        r.masks.push_back(std::move(m));
      }
      w.add(r);
    }
    w.finish();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PretrainBatchTest, FillsStartImagesActionsAndTargetsAlongTheWalk) {
  const data::Dataset d = data::Dataset::open(dir_ / "train.ptnd");
  const run::ViewWalks walks(d.info().views, range(0, 6), 2);
  const std::vector<run::PretrainSample> samples = {{1, 0}, {0, 1}};  // object 1 up from view 0; object 0 down from 0
  const run::PretrainHostBatch b = run::fill_pretrain_batch(d, walks, samples);
  const std::size_t image = 3 * 64 * 64, plane = 64 * 64, B = 2;
  ASSERT_EQ(b.images.size(), B * image);
  ASSERT_EQ(b.target_images.size(), 2 * B * image);
  ASSERT_EQ(b.target_masks.size(), 2 * B * plane);
  auto pixel = [](std::uint32_t o, std::uint32_t v, std::uint32_t c) {
    return (100.0f * o + 10.0f * v + c) / 255.0f * 2 - 1;
  };
  EXPECT_FLOAT_EQ(b.images[0], pixel(1, 0, 0));
  EXPECT_FLOAT_EQ(b.images[image + plane], pixel(0, 0, 1));  // object 0, channel 1 (the image is planar)
  // Step k of object b at [k][b]: object 1 turns to views 1, 2; object 0 to views 5, 4.
  EXPECT_FLOAT_EQ(b.target_images[0 * image], pixel(1, 1, 0));
  EXPECT_FLOAT_EQ(b.target_images[1 * image], pixel(0, 5, 0));
  EXPECT_FLOAT_EQ(b.target_images[2 * image + 2 * plane], pixel(1, 2, 2));
  EXPECT_FLOAT_EQ(b.target_images[3 * image], pixel(0, 4, 0));
  EXPECT_EQ(std::vector<float>(b.actions.begin(), b.actions.begin() + 6), (std::vector<float>{0, 0, 1, 1, 0, 0}));
  // Masks upsampled from 32 to 64: pixel (y, x) is stored (y / 2, x / 2).
  EXPECT_FLOAT_EQ(b.target_masks[0 * plane + 5 * 64 + 31], 51.0f / 255.0f);
  EXPECT_FLOAT_EQ(b.target_masks[0 * plane + 5 * 64 + 32], 0.0f);
  EXPECT_FLOAT_EQ(b.target_masks[3 * plane + 63 * 64 + 0], 4 * 51.0f / 255.0f);
}

TEST(PretrainBatchDraw, IsDeterministicAndInRange) {
  const std::vector<nn::View> stored = nn::view_set(24, 30.0, 15.0);
  const run::ViewWalks walks(stored, range(0, 8), 4);
  data::Rng a(5), b(5);
  const auto x = run::draw_pretrain_batch(a, 10, walks, 32), y = run::draw_pretrain_batch(b, 10, walks, 32);
  ASSERT_EQ(x.size(), 32u);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].record, y[i].record);
    EXPECT_EQ(x[i].walk, y[i].walk);
    EXPECT_LT(x[i].record, 10u);
    EXPECT_LT(x[i].walk, walks.walks().size());
  }
}

}  // namespace
}  // namespace ptn::test
