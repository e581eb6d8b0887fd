// DatasetWriter: validation of records against the info, the temporary file, and
// the atomic replacement of the final file.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "error_of.h"
#include "temp_dir.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/dataset/writer.h"
#include "trainer/data/error.h"

namespace ptn::data {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

DatasetInfo info() {
  DatasetInfo i;
  i.image_width = 8;
  i.image_height = 8;
  i.mask_width = 4;
  i.mask_height = 4;
  i.voxel_resolution = 4;
  i.views = nn::view_set(2);
  i.categories = {"chair", "lamp"};
  return i;
}

// A record of constant content `fill` that fits info().
DatasetRecord record(const std::string& id, std::uint8_t fill) {
  DatasetRecord r;
  r.category = "lamp";
  r.model_id = id;
  r.source = "synth:lamp seed=" + std::to_string(fill);
  for (int k = 0; k < 2; ++k) {
    r.images.emplace_back(8, 8, 3, fill);
    r.masks.emplace_back(4, 4, 1, static_cast<std::uint8_t>(255 - fill));
  }
  r.volume = Volume(4);
  r.volume.at(1, 2, 3) = 1;
  return r;
}

TEST(DatasetWriter, UnfinishedWriterRemovesItsTempFileAndKeepsTheOldFile) {
  TempDir dir{"ptn_writer"};
  const fs::path path = dir.path / "train.ptnd";
  { std::ofstream(path) << "the previous dataset"; }
  {
    DatasetWriter w;
    w.open(path, info());
    w.add(record("a", 1));
    EXPECT_TRUE(fs::exists(path.string() + ".tmp"));
    EXPECT_EQ(read_text(path), "the previous dataset");
  }  // destroyed without finish()
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  EXPECT_EQ(read_text(path), "the previous dataset");
}

TEST(DatasetWriter, FinishReplacesTheFileAndLeavesNoTempFile) {
  TempDir dir{"ptn_writer"};
  const fs::path path = dir.path / "train.ptnd";
  { std::ofstream(path) << "old"; }
  { std::ofstream(path.string() + ".tmp") << "stale temp of a crashed run"; }
  DatasetWriter w;
  w.open(path, info());
  w.add(record("a", 10));
  w.add(record("b", 20));
  EXPECT_EQ(w.size(), 2u);
  w.finish();
  EXPECT_FALSE(w.is_open());
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  const Dataset ds = Dataset::open(path);
  ds.verify();
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds.record(1).model_id, "b");
  EXPECT_EQ(ds.record(1).category_name, "lamp");
  EXPECT_EQ(ds.record(1).category, 1u);
  EXPECT_EQ(ds.record(1).image(1)[5], 20);
  EXPECT_EQ(ds.record(0).mask(0)[3], 245);
  EXPECT_EQ(unpack_volume(ds.record(0)).at(1, 2, 3), 1);
  EXPECT_EQ(unpack_volume(ds.record(0)).occupied(), 1u);
}

TEST(DatasetWriter, AnEmptySplitIsAValidFile) {
  TempDir dir{"ptn_writer"};
  DatasetWriter w;
  w.open(dir.path / "val.ptnd", info());
  w.finish();
  const Dataset ds = Dataset::open(dir.path / "val.ptnd");
  EXPECT_EQ(ds.size(), 0u);
  EXPECT_EQ(ds.info(), info());
}

TEST(DatasetWriter, RejectsRecordsThatDoNotFitTheInfo) {
  TempDir dir{"ptn_writer"};
  const fs::path path = dir.path / "train.ptnd";
  DatasetWriter w;
  EXPECT_NE(error_of([&] { w.add(record("a", 1)); }).find("writer is not open"), std::string::npos);
  w.open(path, info());
  auto expect = [&](DatasetRecord r, const std::string& cause) {
    const std::string e = error_of([&] { w.add(r); });
    EXPECT_NE(e.find(cause), std::string::npos) << e;
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
  };
  DatasetRecord r = record("x", 1);
  r.images[1] = Image(8, 6, 3);
  expect(r, "record 0 ('x'): image 1 is 8x6x3, expected 8x8x3");
  r = record("x", 1);
  r.masks[0] = Image(4, 4, 3);
  expect(r, "mask 0 is 4x4x3, expected 4x4x1");
  r = record("x", 1);
  r.images.pop_back();
  expect(r, "1 images and 2 masks, the info has 2 views");
  r = record("x", 1);
  r.category = "sofa";
  expect(r, "category 'sofa' is not in the info");
  r = record("x", 1);
  r.volume = Volume(8);
  expect(r, "volume is 8^3, expected 4^3");
  r = record("x", 1);
  r.volume.voxels[0] = 255;
  expect(r, "voxels other than 0 and 1");
  r = record("", 1);
  expect(r, "model id length 0");
  // The writer is still usable after rejected records.
  w.add(record("good", 3));
  w.finish();
  const Dataset ds = Dataset::open(path);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds.record(0).model_id, "good");
}

TEST(DatasetWriter, RejectsBadInfos) {
  TempDir dir{"ptn_writer"};
  DatasetWriter w;
  DatasetInfo i = info();
  i.views.clear();
  EXPECT_NE(error_of([&] { w.open(dir.path / "a.ptnd", i); }).find("view count 0"), std::string::npos);
  i = info();
  i.categories = {"chair", "chair"};
  EXPECT_NE(error_of([&] { w.open(dir.path / "a.ptnd", i); }).find("'chair' listed twice"), std::string::npos);
  i = info();
  i.camera.near = i.camera.far;
  EXPECT_NE(error_of([&] { w.open(dir.path / "a.ptnd", i); }).find("near < far"), std::string::npos);
  i = info();
  i.image_channels = 2;
  EXPECT_NE(error_of([&] { w.open(dir.path / "a.ptnd", i); }).find("channels 2"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path / "a.ptnd.tmp"));
  EXPECT_NE(error_of([&] { w.open(dir.path / "missing" / "a.ptnd", info()); }).find("cannot create"),
            std::string::npos);
}

}  // namespace
}  // namespace ptn::data
