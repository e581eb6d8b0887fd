// The conversion pipeline: ordered parallel work, one record per object, a split that
// survives bad objects, and byte-identical output whatever the thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "temp_dir.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/error.h"
#include "trainer/data/pipeline/convert.h"
#include "trainer/data/pipeline/ordered_parallel.h"
#include "trainer/data/synth/synth.h"

namespace ptn::data {
namespace {

namespace fs = std::filesystem;

TEST(OrderedParallel, ConsumesInOrderWithBoundedWindow) {
  std::vector<std::size_t> seen;
  std::atomic<int> running{0}, most{0};
  ordered_parallel<std::size_t>(
      200, 4, 8,
      [&](std::size_t i) {
        most = std::max(most.load(), ++running);
        --running;
        return i * i;
      },
      [&](std::size_t i, Produced<std::size_t>& r) {
        ASSERT_TRUE(r.value);
        EXPECT_EQ(*r.value, i * i);
        seen.push_back(i);
      });
  ASSERT_EQ(seen.size(), 200u);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
  EXPECT_LE(most.load(), 4);
}

TEST(OrderedParallel, ReportsProducerErrorsAndStopsOnConsumerErrors) {
  std::vector<std::string> errors;
  ordered_parallel<int>(
      10, 3, 3,
      [](std::size_t i) -> int {
        if (i % 4 == 1) throw std::runtime_error("bad " + std::to_string(i));
        return 0;
      },
      [&](std::size_t, Produced<int>& r) {
        if (!r.value) errors.push_back(r.error);
      });
  EXPECT_EQ(errors, (std::vector<std::string>{"bad 1", "bad 5", "bad 9"}));
  EXPECT_THROW(ordered_parallel<int>(
                   1000, 2, 4, [](std::size_t) { return 0; },
                   [](std::size_t i, Produced<int>&) {
                     if (i == 10) throw std::logic_error("stop");
                   }),
               std::logic_error);
}

ConvertSettings small_settings(unsigned threads) {
  ConvertSettings s;
  s.info.image_width = s.info.image_height = 32;
  s.info.mask_width = s.info.mask_height = 16;
  s.info.voxel_resolution = 16;
  s.info.views = nn::view_set(4);
  s.render.supersample = 2;
  s.threads = threads;
  return s;
}

std::vector<SourceObject> synth_sources(std::size_t n, bool with_bad) {
  std::vector<SourceObject> out;
  for (std::size_t i = 0; i < n; ++i) {
    SourceObject o;
    o.category = i % 2 ? "table" : "chair";
    o.model_id = o.category + "-" + std::to_string(i);
    o.source = "test";
    if (with_bad && i == 2)
      o.mesh = [] { return Mesh{}; };  // no faces: the normaliser refuses it
    else
      o.mesh = [c = o.category, i] { return synth_object(c, i); };
    out.push_back(std::move(o));
  }
  return out;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(ConvertObject, GivesOneImageAndMaskPerViewAndAFilledVolume) {
  const ConvertSettings s = small_settings(1);
  const DatasetRecord r = convert_object(synth_sources(1, false)[0], s);
  ASSERT_EQ(r.images.size(), 4u);
  ASSERT_EQ(r.masks.size(), 4u);
  EXPECT_EQ(r.images[0].width, 32u);
  EXPECT_EQ(r.masks[0].width, 16u);
  EXPECT_EQ(r.volume.size, 16u);
  EXPECT_GT(r.volume.occupied(), 50u);
  std::size_t covered = 0;
  for (auto v : r.masks[0].pixels) covered += v > 127;
  EXPECT_GT(covered, 10u);
}

TEST(WriteSplit, SkipsBadObjectsAndIsIndependentOfThreads) {
  const TempDir tmp("ptn_pipeline");
  const fs::path& dir = tmp.path;
  const auto objects = synth_sources(7, true);
  const SplitReport one = write_split(dir / "a.ptnd", objects, small_settings(1));
  const SplitReport four = write_split(dir / "b.ptnd", objects, small_settings(4));
  EXPECT_EQ(one.written, 6u);
  ASSERT_EQ(one.skipped.size(), 1u);
  EXPECT_NE(one.skipped[0].find("chair-2"), std::string::npos) << one.skipped[0];
  EXPECT_EQ(four.written, 6u);
  EXPECT_EQ(read_bytes(dir / "a.ptnd"), read_bytes(dir / "b.ptnd"));
  const Dataset d = Dataset::open(dir / "a.ptnd");
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d.record(2).model_id, "table-3");  // order kept, the bad one left out
  EXPECT_EQ(d.info().categories, (std::vector<std::string>{"chair", "table"}));
  d.verify();

  std::vector<SourceObject> all_bad = synth_sources(3, false);
  for (auto& o : all_bad) o.mesh = [] { return Mesh{}; };
  EXPECT_THROW(write_split(dir / "c.ptnd", all_bad, small_settings(2)), DataError);
  EXPECT_FALSE(fs::exists(dir / "c.ptnd"));
}

}  // namespace
}  // namespace ptn::data
