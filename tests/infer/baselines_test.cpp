// Baselines on a tiny dataset written here, nearest-neighbour search, IoU and input images.
#include <gtest/gtest.h>

#include "tests/data/temp_dir.h"
#include "trainer/data/dataset/writer.h"
#include "trainer/infer/baselines.h"
#include "trainer/infer/error.h"
#include "trainer/infer/input.h"
#include "trainer/infer/iou.h"
#include "trainer/infer/nearest.h"
#include "trainer/infer/predictor.h"

namespace ptn::infer {
namespace {

// Record r's volume: slab A (d < 8) for records 0 and 2, slab B (d >= 24) for record 1.
bool occupied(std::uint32_t r, std::uint32_t d) { return r == 1 ? d >= 24 : d < 8; }

// Three objects of two categories, two views each; every image one flat grey, distinct.
std::filesystem::path write_tiny(const std::filesystem::path& dir) {
  data::DatasetInfo info;
  info.views = nn::view_set(2, 30.0, 90.0);
  info.categories = {"a", "b"};
  data::DatasetWriter w;
  const std::filesystem::path path = dir / "train.ptnd";
  w.open(path, info);
  for (std::uint32_t r = 0; r < 3; ++r) {
    data::DatasetRecord rec;
    rec.category = info.categories[r == 1 ? 1 : 0];
    rec.model_id = std::string("object").append(1, static_cast<char>('0' + r));
    rec.source = "test";
    for (std::uint32_t k = 0; k < 2; ++k) {
      rec.images.emplace_back(64, 64, 3, static_cast<std::uint8_t>(20 + 80 * r + 30 * k));
      rec.masks.emplace_back(32, 32, 1, 0);
    }
    rec.volume = data::Volume(32);
    for (std::uint32_t d = 0; d < 32; ++d)
      for (std::uint32_t h = 0; h < 32; ++h)
        for (std::uint32_t x = 0; x < 32; ++x) rec.volume.at(d, h, x) = occupied(r, d);
    w.add(rec);
  }
  w.finish();
  return path;
}

TEST(Baselines, MeanShapeIsTheVoxelwiseMean) {
  data::TempDir dir("ptn_infer");
  const data::Dataset d = data::Dataset::open(write_tiny(dir.path));
  const std::vector<float> mean = mean_shape(d);
  ASSERT_EQ(mean.size(), kVolumeFloats);
  for (std::uint32_t dd = 0; dd < 32; ++dd) {
    const float want = dd < 8 ? 2.0f / 3.0f : dd >= 24 ? 1.0f / 3.0f : 0.0f;
    EXPECT_FLOAT_EQ(mean[(dd * 32 + 5) * 32 + 7], want) << dd;
  }
  // At 0.5 the mean shape is slab A: IoU 1 with records 0 and 2, 0 with record 1.
  const std::vector<run::Sample> all{{0, 0}, {1, 0}};
  const std::vector<float> truth = sample_volumes(d, all);
  EXPECT_DOUBLE_EQ(voxel_iou(mean, std::span(truth).first(kVolumeFloats)), 1.0);
  EXPECT_DOUBLE_EQ(voxel_iou(mean, std::span(truth).subspan(kVolumeFloats)), 0.0);
}

TEST(Baselines, SubsampleIsEvenAndBounded) {
  data::TempDir dir("ptn_infer");
  const data::Dataset d = data::Dataset::open(write_tiny(dir.path));
  const std::vector<std::uint32_t> both{0, 1};
  const std::vector<run::Sample> four = training_subsample(d, 4, both);  // pairs floor(i * 6 / 4) = 0, 1, 3, 4
  ASSERT_EQ(four.size(), 4u);
  const std::uint32_t want[4][2] = {{0, 0}, {0, 1}, {1, 1}, {2, 0}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(four[i].record, want[i][0]) << i;
    EXPECT_EQ(four[i].view, want[i][1]) << i;
  }
  EXPECT_EQ(training_subsample(d, 100, both).size(), 6u);
  EXPECT_EQ(training_subsample(d, 1, both).size(), 1u);
}

TEST(Baselines, SubsampleKeepsToTheGivenViews) {
  data::TempDir dir("ptn_infer");
  const data::Dataset d = data::Dataset::open(write_tiny(dir.path));
  const std::vector<std::uint32_t> second{1};
  const std::vector<run::Sample> all = training_subsample(d, 100, second);
  ASSERT_EQ(all.size(), 3u);  // every record, from view 1 only
  for (std::uint32_t r = 0; r < 3; ++r) {
    EXPECT_EQ(all[r].record, r);
    EXPECT_EQ(all[r].view, 1u);
  }
  const std::vector<run::Sample> two = training_subsample(d, 2, second);  // pairs 0 and 1 of 3
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].record, 1u);
  EXPECT_EQ(two[1].view, 1u);
}

TEST(Baselines, PixelNeighbourFindsTheSameObject) {
  data::TempDir dir("ptn_infer");
  const data::Dataset d = data::Dataset::open(write_tiny(dir.path));
  const std::vector<run::Sample> candidates = training_subsample(d, 100, std::vector<std::uint32_t>{0, 1});
  const NearestIndex index(sample_images(d, candidates), kImageFloats);
  EXPECT_EQ(index.size(), 6u);
  // Record 1 view 1 (grey 130), brightened a little: nearest is still candidate 3 = (1, 1).
  std::vector<float> query = sample_images(d, std::vector<run::Sample>{{1, 1}});
  for (float& x : query) x += 0.05f;
  const std::vector<std::size_t> got = index.nearest(query);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], 3u);
  EXPECT_EQ(candidates[got[0]].record, 1u);
}

TEST(Nearest, ExactDistancesAndTies) {
  const NearestIndex index({0, 0, 3, 4, -3, -4, 3, 4}, 2);  // rows 1 and 3 equal: ties go to 1
  const std::vector<std::size_t> got = index.nearest(std::vector<float>{2.9f, 4.2f, -1, -1, 0.1f, 0.0f});
  EXPECT_EQ(got, (std::vector<std::size_t>{1, 0, 0}));
  EXPECT_TRUE(index.nearest({}).empty());
  EXPECT_THROW(index.nearest(std::vector<float>{1, 2, 3}), InferError);
  EXPECT_THROW(NearestIndex({1, 2, 3}, 2), InferError);
  EXPECT_THROW(NearestIndex({}, 2), InferError);
}

TEST(Iou, CountsAtTheThreshold) {
  const std::vector<float> pred{0.6f, 0.4f, 0.9f, 0.1f, 0.5f}, truth{1, 1, 0, 0, 1};
  EXPECT_DOUBLE_EQ(voxel_iou(pred, truth), 1.0 / 4.0);        // 0.5 itself is not occupied
  EXPECT_DOUBLE_EQ(voxel_iou(pred, truth, 0.3f), 3.0 / 4.0);  // 0.4 and 0.5 join
  EXPECT_DOUBLE_EQ(voxel_iou(std::vector<float>{0.1f, 0.2f}, std::vector<float>{0, 0}), 1.0);  // both empty
  EXPECT_THROW(voxel_iou(pred, std::vector<float>{1}), InferError);
}

TEST(Input, AnySizeBecomesTheModelsInput) {
  data::Image grey(100, 50, 1, 255);
  for (std::uint32_t r = 10; r < 30; ++r)
    for (std::uint32_t c = 20; c < 60; ++c) grey.at(r, c)[0] = 0;
  const data::Image in = model_input_image(grey);
  EXPECT_EQ(in.width, 64u);
  EXPECT_EQ(in.height, 64u);
  EXPECT_EQ(in.channels, 3u);
  EXPECT_EQ(in.at(32, 32)[1], 0);  // the dark box, centred
  EXPECT_EQ(in.at(1, 1)[0], 255);  // on white
  const std::vector<float> f = input_floats(in);
  ASSERT_EQ(f.size(), kImageFloats);
  EXPECT_FLOAT_EQ(f[32 * 64 + 32], -1.0f);
  EXPECT_FLOAT_EQ(f[2 * 4096 + 64 + 1], 1.0f);
  const data::Image same = model_input_image(data::Image(64, 64, 3, 77));
  EXPECT_EQ(same.pixels, std::vector<std::uint8_t>(64 * 64 * 3, 77));  // 64x64 is kept as it is
  EXPECT_THROW(model_input_image(data::Image()), InferError);
  EXPECT_THROW(input_floats(data::Image(32, 32, 3)), InferError);
}

}  // namespace
}  // namespace ptn::infer
