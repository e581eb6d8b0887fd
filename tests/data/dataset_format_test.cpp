// The .ptnd format: CRC-32C, a byte-exact round trip, a golden file, and open()
// rejecting corrupt, truncated and foreign files with a clear DataError.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "error_of.h"
#include "temp_dir.h"
#include "trainer/data/dataset/crc32c.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/dataset/writer.h"
#include "trainer/data/error.h"
#include "trainer/data/rng.h"

namespace ptn::data {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A record of pseudo-random content that fits `info`.
DatasetRecord random_record(const DatasetInfo& info, Rng& rng, const std::string& category, const std::string& id) {
  DatasetRecord r;
  r.category = category;
  r.model_id = id;
  r.source = "meshes/" + category + "/" + id + ".obj";
  for (std::uint32_t k = 0; k < info.view_count(); ++k) {
    Image im(info.image_width, info.image_height, info.image_channels);
    for (auto& p : im.pixels) p = static_cast<std::uint8_t>(rng.next());
    Image m(info.mask_width, info.mask_height, 1);
    for (auto& p : m.pixels) p = static_cast<std::uint8_t>(rng.next());
    r.images.push_back(std::move(im));
    r.masks.push_back(std::move(m));
  }
  r.volume = Volume(info.voxel_resolution);
  for (auto& v : r.volume.voxels) v = rng.chance(0.3) ? 1 : 0;
  return r;
}

DatasetInfo small_info() {
  DatasetInfo info;
  info.image_width = 5;
  info.image_height = 3;
  info.image_channels = 3;
  info.mask_width = 4;
  info.mask_height = 2;
  info.voxel_resolution = 5;  // 125 bits: the last byte is partly padding
  info.views = nn::view_set(3, 20.0, 120.0);
  info.camera = nn::camera_preset(nn::CameraPreset::Original);
  info.categories = {"chair", "table"};
  return info;
}

// Writes records to path and returns them.
std::vector<DatasetRecord> write_dataset(const fs::path& path, const DatasetInfo& info, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<DatasetRecord> records;
  DatasetWriter w;
  w.open(path, info);
  for (int i = 0; i < count; ++i) {
    records.push_back(
        random_record(info, rng, info.categories[i % info.categories.size()], "model_" + std::to_string(i)));
    w.add(records.back());
  }
  w.finish();
  return records;
}

void expect_record_equal(const RecordView& v, const DatasetRecord& r, const DatasetInfo& info) {
  EXPECT_EQ(v.category_name, r.category);
  EXPECT_EQ(info.categories[v.category], r.category);
  EXPECT_EQ(v.model_id, r.model_id);
  EXPECT_EQ(v.source, r.source);
  ASSERT_EQ(v.view_count, info.view_count());
  for (std::uint32_t k = 0; k < v.view_count; ++k) {
    const auto im = v.image(k);
    const auto m = v.mask(k);
    EXPECT_TRUE(std::equal(im.begin(), im.end(), r.images[k].pixels.begin(), r.images[k].pixels.end())) << k;
    EXPECT_TRUE(std::equal(m.begin(), m.end(), r.masks[k].pixels.begin(), r.masks[k].pixels.end())) << k;
  }
  const Volume vol = unpack_volume(v);
  EXPECT_EQ(vol.size, r.volume.size);
  EXPECT_EQ(vol.voxels, r.volume.voxels);
}

TEST(DatasetCrc32c, MatchesTheStandardCheckValues) {
  const std::string digits = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(digits.data());
  EXPECT_EQ(crc32c({p, digits.size()}), 0xE3069283u);  // the CRC-32C check value
  EXPECT_EQ(crc32c({}), 0u);
  const std::vector<std::uint8_t> zeros(32, 0), ones(32, 0xFF);
  EXPECT_EQ(crc32c(zeros), 0x8A9136AAu);  // RFC 3720 (iSCSI) test vectors
  EXPECT_EQ(crc32c(ones), 0x62A8AB43u);
  // Incremental over any split (the slicing-by-8 path and the byte tail agree).
  Rng rng(7);
  std::vector<std::uint8_t> data(1000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng.next());
  const std::uint32_t whole = crc32c(data);
  for (std::size_t cut : {0, 1, 7, 8, 9, 500, 999, 1000})
    EXPECT_EQ(crc32c(std::span(data).subspan(cut), crc32c(std::span(data).first(cut))), whole) << cut;
}

TEST(DatasetFormat, RoundTripGivesBackEveryByte) {
  TempDir dir{"ptn_dataset"};
  DatasetInfo info;  // the defaults: 24 views, 64x64 RGB, 32x32 masks, 32^3
  info.categories = {"airplane", "chair", "table"};
  const fs::path path = dir.path / "train.ptnd";
  const auto records = write_dataset(path, info, 4, 11);
  const Dataset ds = Dataset::open(path);
  EXPECT_EQ(ds.info(), info);
  ASSERT_EQ(ds.size(), records.size());
  ds.verify();
  for (std::size_t i = 0; i < records.size(); ++i) expect_record_equal(ds.record(i), records[i], info);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  // The file is exactly header + records + index (docs/dataset.md).
  std::uint64_t expected = header_bytes(info) + records.size() * kIndexEntryBytes;
  for (const auto& r : records)
    expected +=
        record_layout(info, static_cast<std::uint32_t>(r.model_id.size()), static_cast<std::uint32_t>(r.source.size()))
            .size;
  EXPECT_EQ(fs::file_size(path), expected);
}

TEST(DatasetFormat, RoundTripOfOddSizesAndGreyImages) {
  TempDir dir{"ptn_dataset"};
  DatasetInfo info = small_info();
  info.image_channels = 1;
  const fs::path path = dir.path / "odd.ptnd";
  const auto records = write_dataset(path, info, 5, 12);
  const Dataset ds = Dataset::open(path);
  EXPECT_EQ(ds.info(), info);
  ASSERT_EQ(ds.size(), 5u);
  for (std::size_t i = 0; i < records.size(); ++i) expect_record_equal(ds.record(i), records[i], info);
  // Sections are 8-byte aligned in the file, so in the (page-aligned) mapping too.
  auto aligned = [](const std::uint8_t* q) { return reinterpret_cast<std::uintptr_t>(q) % 8 == 0; };
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const RecordView v = ds.record(i);
    EXPECT_TRUE(aligned(v.images.data()) && aligned(v.masks.data()) && aligned(v.voxels.data())) << i;
  }
}

TEST(DatasetFormat, UnpacksToFloats) {
  TempDir dir{"ptn_dataset"};
  const DatasetInfo info = small_info();
  const fs::path path = dir.path / "f.ptnd";
  const auto records = write_dataset(path, info, 1, 13);
  const Dataset ds = Dataset::open(path);
  const RecordView v = ds.record(0);
  const DatasetRecord& r = records[0];
  std::vector<float> vol(125), mask(8), image(45);
  unpack_volume(v, std::span<float>(vol));
  for (std::size_t i = 0; i < vol.size(); ++i) EXPECT_EQ(vol[i], r.volume.voxels[i] ? 1.0f : 0.0f);
  unpack_mask(v, 2, mask);
  for (std::size_t i = 0; i < mask.size(); ++i) EXPECT_EQ(mask[i], r.masks[2].pixels[i] / 255.0f);  // exact
  unpack_image(v, 1, image);
  // Planar [C, H, W]: channel c of pixel (row, col) is element (c * H + row) * W + col.
  for (std::uint32_t c = 0; c < 3; ++c)
    for (std::uint32_t row = 0; row < 3; ++row)
      for (std::uint32_t col = 0; col < 5; ++col)
        EXPECT_EQ(image[(c * 3 + row) * 5 + col], r.images[1].at(row, col)[c] / 255.0f);
  std::vector<float> wrong(7);
  EXPECT_NE(error_of([&] { unpack_mask(v, 0, wrong); }), "");
  EXPECT_NE(error_of([&] { unpack_mask(v, 3, mask); }), "");  // view 3 of 3
  EXPECT_NE(error_of([&] { unpack_volume(v, std::span<float>(wrong)); }), "");
  EXPECT_NE(error_of([&] { (void)ds.record(1); }), "");
}

// A dataset that fixes the v1 layout: any change to it must bump kFormatVersion.
// PTN_UPDATE_GOLDEN=1 rewrites the fixture (after a deliberate version bump).
TEST(DatasetFormat, MatchesTheGoldenFileOfVersion1) {
  TempDir dir{"ptn_dataset"};
  const fs::path fresh = dir.path / "golden.ptnd";
  DatasetInfo info = small_info();
  info.views = nn::view_set(2, 30.0, 15.0);
  const auto records = write_dataset(fresh, info, 2, 2024);
  const fs::path golden = fs::path(PTN_TEST_FILES) / "dataset_golden_v1.ptnd";
  if (std::getenv("PTN_UPDATE_GOLDEN") != nullptr) fs::copy_file(fresh, golden, fs::copy_options::overwrite_existing);
  EXPECT_EQ(read_bytes(fresh), read_bytes(golden)) << "the writer's bytes changed: see docs/dataset.md, Versions";
  const Dataset ds = Dataset::open(golden);
  ds.verify();
  EXPECT_EQ(ds.info(), info);
  ASSERT_EQ(ds.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) expect_record_equal(ds.record(i), records[i], info);
  // Values read from the golden file by the Python reader of docs/dataset.md.
  const RecordView r0 = ds.record(0);
  const auto px = r0.image(1).subspan((2 * 5 + 4) * 3, 3);  // view 1, row 2, column 4
  EXPECT_EQ(std::vector<int>(px.begin(), px.end()), (std::vector<int>{252, 220, 231}));
  EXPECT_EQ(r0.mask(0)[1 * 4 + 3], 61);
  const Volume v0 = unpack_volume(r0);
  EXPECT_EQ(v0.occupied(), 37u);
  EXPECT_EQ(unpack_volume(ds.record(1)).occupied(), 36u);
  EXPECT_EQ((std::vector<int>{v0.at(1, 2, 0), v0.at(1, 2, 1), v0.at(1, 2, 2), v0.at(1, 2, 3), v0.at(1, 2, 4)}),
            (std::vector<int>{1, 1, 1, 0, 1}));
  EXPECT_EQ(ds.record(1).mask(0)[1 * 4 + 3], 193);
}

class DatasetOpen : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.path / "small.ptnd";
    records_ = write_dataset(path_, small_info(), 3, 99);
    bytes_ = read_bytes(path_);
    const Dataset ds = Dataset::open(path_);
    header_end_ = header_bytes(ds.info());
    index_offset_ = bytes_.size() - 3 * kIndexEntryBytes;
  }
  // open() of the given bytes; returns its error ("" if it opened).
  std::string open_bytes(const std::vector<std::uint8_t>& bytes) {
    const fs::path p = dir_.path / "mutated.ptnd";
    write_bytes(p, bytes);
    return error_of([&] { (void)Dataset::open(p); });
  }

  TempDir dir_{"ptn_dataset"};
  fs::path path_;
  std::vector<DatasetRecord> records_;
  std::vector<std::uint8_t> bytes_;
  std::size_t header_end_ = 0, index_offset_ = 0;
};

TEST_F(DatasetOpen, EveryFlippedByteOfHeaderOrIndexFailsOpen) {
  ASSERT_EQ(open_bytes(bytes_), "");
  std::vector<std::size_t> positions;
  for (std::size_t i = 0; i < header_end_; ++i) positions.push_back(i);
  for (std::size_t i = index_offset_; i < bytes_.size(); ++i) positions.push_back(i);
  for (std::size_t i : positions) {
    auto b = bytes_;
    b[i] ^= 0x10;
    EXPECT_NE(open_bytes(b), "") << "byte " << i;
  }
  auto b = bytes_;
  b[80] ^= 1;  // a bit of the camera distance: only the checksum can tell
  EXPECT_NE(open_bytes(b).find("checksum mismatch"), std::string::npos) << open_bytes(b);
}

TEST_F(DatasetOpen, AFlippedRecordByteFailsThatRecordsVerification) {
  const Dataset clean = Dataset::open(path_);
  auto size_of = [&](const DatasetRecord& r) {
    return record_layout(clean.info(), static_cast<std::uint32_t>(r.model_id.size()),
                         static_cast<std::uint32_t>(r.source.size()))
        .size;
  };
  // Every byte of record 1, from its magic to the end of its padding.
  const std::size_t rec_begin = header_end_ + size_of(records_[0]);
  const std::size_t rec_size = size_of(records_[1]);
  ASSERT_EQ(std::memcmp(bytes_.data() + rec_begin, "PTNR", 4), 0);
  for (std::size_t i = rec_begin; i < rec_begin + rec_size; ++i) {
    auto b = bytes_;
    b[i] ^= 0x01;
    const fs::path p = dir_.path / "rec.ptnd";
    write_bytes(p, b);
    const Dataset ds = Dataset::open(p);  // header and index are intact
    EXPECT_NO_THROW(ds.verify_record(0));
    EXPECT_NO_THROW(ds.verify_record(2));
    const std::string e = error_of([&] { ds.verify_record(1); });
    EXPECT_NE(e.find("record 1: checksum mismatch"), std::string::npos) << "byte " << i << ": " << e;
    EXPECT_NE(error_of([&] { ds.verify(); }), "");
    // record() stays safe: it either gives a view or rejects the metadata.
    const std::string r = error_of([&] { (void)ds.record(1); });
    if (i < rec_begin + kRecordFixedBytes) {
      EXPECT_NE(r.find("metadata disagrees"), std::string::npos) << i;
    }
  }
}

TEST_F(DatasetOpen, TruncatedFilesAreNamedSo) {
  for (std::size_t keep : {bytes_.size() - 1, bytes_.size() / 2, std::size_t{200}, std::size_t{112}, std::size_t{60},
                           std::size_t{10}, std::size_t{5}}) {
    const std::vector<std::uint8_t> b(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_NE(open_bytes(b).find("truncated"), std::string::npos) << keep << ": " << open_bytes(b);
  }
  auto longer = bytes_;
  longer.push_back(0);
  EXPECT_NE(open_bytes(longer).find("the file has"), std::string::npos) << open_bytes(longer);
}

TEST_F(DatasetOpen, ForeignFilesGetClearErrors) {
  auto b = bytes_;
  b[0] = 'X';
  EXPECT_NE(open_bytes(b).find("not a PTN dataset (bad magic)"), std::string::npos);
  const std::string text = "solid cube\nfacet normal 0 0 1\n";
  EXPECT_NE(open_bytes({text.begin(), text.end()}).find("bad magic"), std::string::npos);
  EXPECT_NE(open_bytes({}).find("empty file"), std::string::npos) << open_bytes({});

  b = bytes_;
  b[8] = 2;  // version 2, the checksum untouched: the version is checked first
  EXPECT_NE(open_bytes(b).find("written by a newer ptn-data: version 2, this reads 1"), std::string::npos)
      << open_bytes(b);

  const std::string dir_error = error_of([&] { (void)Dataset::open(dir_.path); });
  EXPECT_NE(dir_error.find("is a directory"), std::string::npos) << dir_error;
  EXPECT_NE(dir_error.find(dir_.path.string()), std::string::npos);
  const std::string missing = error_of([&] { (void)Dataset::open(dir_.path / "nope.ptnd"); });
  EXPECT_NE(missing.find("nope.ptnd: cannot open"), std::string::npos) << missing;
  const fs::path fifo = dir_.path / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { (void)Dataset::open(fifo); }).find("not a regular file"), std::string::npos);
}

// Arbitrary bytes: open() and every accessor must end in a DataError or a result,
// never a crash (ASan/UBSan builds make this stricter).
TEST_F(DatasetOpen, SurvivesRandomMutations) {
  Rng rng(5);
  int opened = 0;
  for (int iter = 0; iter < 1500; ++iter) {
    auto b = bytes_;
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits; ++e) {
      switch (rng.below(3)) {
        case 0: b[rng.below(static_cast<std::uint32_t>(b.size()))] = static_cast<std::uint8_t>(rng.next()); break;
        case 1: b.resize(rng.below(static_cast<std::uint32_t>(b.size()) + 1)); break;
        default: {  // a plausible field value at a random aligned spot of the header or index
          const std::size_t at = (rng.below(static_cast<std::uint32_t>(b.size() / 4 + 1)) * 4);
          const std::uint32_t v = rng.chance(0.5) ? rng.below(64) : 0xFFFFFFFFu - rng.below(4);
          for (int k = 0; k < 4 && at + static_cast<std::size_t>(k) < b.size(); ++k)
            b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
        }
      }
      if (b.empty()) break;
    }
    // Half the time, re-seal the checksum so that the checks behind it are reached too.
    if (rng.chance(0.5) && b.size() >= kFixedHeaderBytes) {
      std::uint64_t hb = 0, io = 0;
      for (int k = 3; k >= 0; --k) hb = (hb << 8) | b[12 + static_cast<std::size_t>(k)];
      for (int k = 7; k >= 0; --k) io = (io << 8) | b[24 + static_cast<std::size_t>(k)];
      if (hb >= kFixedHeaderBytes && hb <= b.size() && io <= b.size()) {
        const std::uint32_t crc = header_checksum(std::span(b).first(hb), std::span(b).subspan(io));
        for (int k = 0; k < 4; ++k)
          b[kHeaderChecksumOffset + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(crc >> (8 * k));
      }
    }
    const fs::path p = dir_.path / "fuzz.ptnd";
    write_bytes(p, b);
    try {
      const Dataset ds = Dataset::open(p);
      ++opened;
      for (std::size_t i = 0; i < ds.size(); ++i) {
        try {
          const RecordView v = ds.record(i);
          (void)unpack_volume(v);
          ds.verify_record(i);
        } catch (const DataError&) {
        }
      }
    } catch (const DataError&) {
    }
  }
  EXPECT_LT(opened, 1500);  // most mutations must be caught at open
}

TEST_F(DatasetOpen, CheckCompatibleNamesTheFirstMismatch) {
  const Dataset ds = Dataset::open(path_);
  ExpectedLayout x;
  x.image_size = 5;
  EXPECT_NE(
      error_of([&] { ds.check_compatible(x); }).find("incompatible image size: the dataset has 5x3, expected 5x5"),
      std::string::npos)
      << error_of([&] { ds.check_compatible(x); });

  TempDir dir{"ptn_dataset"};
  DatasetInfo info;  // defaults
  info.categories = {"chair"};
  write_dataset(dir.path / "d.ptnd", info, 1, 3);
  const Dataset d = Dataset::open(dir.path / "d.ptnd");
  ExpectedLayout ok;
  ok.views = nn::view_set();
  EXPECT_EQ(error_of([&] { d.check_compatible(ok); }), "");
  auto expect_field = [&](ExpectedLayout e, const std::string& field) {
    const std::string msg = error_of([&] { d.check_compatible(e); });
    EXPECT_NE(msg.find("incompatible " + field), std::string::npos) << msg;
  };
  ExpectedLayout e = ok;
  e.mask_size = 16;
  expect_field(e, "mask size: the dataset has 32x32, expected 16x16");
  e = ok;
  e.voxel_resolution = 64;
  expect_field(e, "voxel resolution: the dataset has 32, expected 64");
  e = ok;
  e.view_count = 8;
  expect_field(e, "view count: the dataset has 24, expected 8");
  e = ok;
  e.image_channels = 1;
  expect_field(e, "image channels");
  e = ok;
  e.views[3].elevation = 31;
  expect_field(e, "view 3");
  e = ok;
  e.camera = nn::camera_preset(nn::CameraPreset::Original);
  expect_field(e, "camera focal");
  e = ok;
  e.camera.far *= 1 + 1e-6;  // beyond the 1e-9 relative tolerance
  expect_field(e, "camera far");
  e = ok;
  e.camera.far *= 1 + 1e-12;  // within it
  EXPECT_EQ(error_of([&] { d.check_compatible(e); }), "");
}

}  // namespace
}  // namespace ptn::data
