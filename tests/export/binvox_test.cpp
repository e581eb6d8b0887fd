#include "trainer/export/binvox.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/data/temp_dir.h"
#include "trainer/export/error.h"
#include "trainer/export/file_bytes.h"

namespace ptn::out {
namespace {

// Splits a binvox file into its header text and the voxels in file order (x, z, y fastest),
// decoded here independently of decode_binvox.
std::pair<std::string, std::vector<std::uint8_t>> split(const std::vector<std::uint8_t>& bytes) {
  const std::string all(bytes.begin(), bytes.end());
  const std::size_t end = all.find("data\n") + 5;
  std::vector<std::uint8_t> voxels;
  for (std::size_t i = end; i + 1 < bytes.size(); i += 2) voxels.insert(voxels.end(), bytes[i + 1], bytes[i]);
  return {all.substr(0, end), voxels};
}

TEST(Binvox, HeaderPlacesVoxelCentresOnTheVolumeFrame) {
  data::Volume v(5);
  const auto [header, voxels] = split(encode_binvox(v));
  EXPECT_EQ(header, "#binvox 1\ndim 5 5 5\ntranslate -1.25 -1.25 -1.25\nscale 2.5\ndata\n");
  EXPECT_EQ(voxels.size(), 125u);
}

TEST(Binvox, AxesAreTheOnesDocsCameraGives) {
  // One voxel at (d, h, w) = (1, 2, 3) of N = 5: binvox x = N - 1 - w = 1, z = d = 1, y = h = 2.
  constexpr std::uint32_t n = 5;
  data::Volume v(n);
  v.at(1, 2, 3) = 1;
  const auto bytes = encode_binvox(v);
  const auto [header, voxels] = split(bytes);
  ASSERT_EQ(voxels.size(), 125u);
  for (std::size_t i = 0; i < voxels.size(); ++i) EXPECT_EQ(voxels[i], i == (1 * n + 1) * n + 2 ? 1 : 0) << i;
  // Its centre in the file's world frame, translate + (index + 1/2) scale / N, is (-p2, p1, p0).
  const BinvoxFile f = decode_binvox(bytes, "v.binvox");
  auto p = [](double i) { return 2 * i / (n - 1) - 1; };
  const double ix[3] = {1, 2, 1};  // binvox (x, y, z) indices
  const double expect[3] = {-p(3), p(2), p(1)};
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(f.translate[a] + (ix[a] + 0.5) * f.scale / n, expect[a], 1e-12) << a;
}

TEST(Binvox, AsymmetricVolumeSurvivesWriteAndRead) {
  const data::TempDir dir("ptn_binvox");
  constexpr std::uint32_t n = 16;
  std::vector<float> values(n * n * n);
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w)
        values[(d * n + h) * n + w] = float((d * 7 + h * h * 3 + w * 5 + d * w) % 11) / 10.0f;
  values[5] = std::nanf("");
  write_binvox(dir.path / "p.binvox", values, 0.45f);
  const BinvoxFile f = read_binvox(dir.path / "p.binvox");
  ASSERT_EQ(f.volume.size, n);
  std::size_t occupied = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(f.volume.voxels[i], values[i] > 0.45f ? 1 : 0) << i;
    occupied += f.volume.voxels[i];
  }
  EXPECT_GT(occupied, 1000u);
  EXPECT_LT(occupied, 3000u);
  EXPECT_EQ(f.volume.voxels[5], 0);  // NaN is empty
  EXPECT_DOUBLE_EQ(f.scale, 2.0 * 16 / 15);
  EXPECT_DOUBLE_EQ(f.translate[1], -16.0 / 15);
}

TEST(Binvox, LongRunsSplitAt255) {
  data::Volume v(8);
  std::fill(v.voxels.begin(), v.voxels.end(), 1);
  const auto bytes = encode_binvox(v);
  const std::string all(bytes.begin(), bytes.end());
  const std::size_t data = all.find("data\n") + 5;
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(data), bytes.end()),
            (std::vector<std::uint8_t>{1, 255, 1, 255, 1, 2}));
  EXPECT_EQ(decode_binvox(bytes, "full").volume.occupied(), 512u);
}

TEST(Binvox, RejectsMalformedFilesWithOneLineNamingThem) {
  auto file = [](const std::string& header, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> b(header.begin(), header.end());
    b.insert(b.end(), data.begin(), data.end());
    return b;
  };
  const std::string head = "#binvox 1\ndim 2 2 2\ntranslate 0 0 0\nscale 1\ndata\n";
  const std::vector<std::pair<std::vector<std::uint8_t>, std::string>> cases = {
      {file("", {}), "'data'"},
      {file("#binvex 1\n", {}), "magic"},
      {file(head, {0, 7}), "voxels"},
      {file(head, {0, 7, 1, 2}), "more than 8"},
      {file(head, {2, 8}), "not 0 or 1"},
      {file("#binvox 1\ndim 2 2 3\ntranslate 0 0 0\nscale 1\ndata\n", {0, 12}), "cubic"},
      {file("#binvox 1\ndim 512 512 512\ntranslate 0 0 0\nscale 1\ndata\n", {0, 255, 0, 255}), "cannot hold"},
      {file("#binvox 1\ndim 513 513 513\ntranslate 0 0 0\nscale 1\ndata\n", {}), "2 .. 512"},
      {file("#binvox 1\ndim 2 2 2\ntranslate 0 nan 0\nscale 1\ndata\n", {0, 8}), "finite"},
      {file("#binvox 1\ndim 2 2 2\ntranslate 0 0 0\nscale -1\ndata\n", {0, 8}), "positive"},
      {file("#binvox 1\ndim 2 2 2\nscale 1\ndata\n", {0, 8}), "translate"},
      {file("#binvox 1\ndim 2 2 2\ntranslate 0 0 0\nscale 1\nfoo\ndata\n", {0, 8}), "unknown"},
      {file("#binvox 1\ntranslate 0 0 0\nscale 1\ndata\n", {0, 8}), "no 'dim'"},
      {file("#binvox 1\ndim 2 x 2\ntranslate 0 0 0\nscale 1\ndata\n", {0, 8}), "three integers"},
  };
  for (const auto& [bytes, why] : cases) {
    try {
      decode_binvox(bytes, "bad.binvox");
      ADD_FAILURE() << "accepted, expected: " << why;
    } catch (const ExportError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("bad.binvox: ", 0), 0u) << what;
      EXPECT_NE(what.find(why), std::string::npos) << what;
    }
  }
  EXPECT_EQ(decode_binvox(file(head, {0, 3, 1, 5, 9, 9}), "ok").volume.occupied(), 5u);  // trailing bytes ignored
}

TEST(Binvox, EveryTruncationAndManyMutationsFailCleanly) {
  data::Volume v(6);
  for (std::size_t i = 0; i < v.voxels.size(); i += 3) v.voxels[i] = 1;
  const auto good = encode_binvox(v);
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_THROW(decode_binvox(std::span(good).first(n), "t"), ExportError) << n;
  std::uint32_t seed = 99;
  for (int trial = 0; trial < 3000; ++trial) {
    auto bytes = good;
    for (int k = 0; k < 2; ++k) {
      seed = seed * 1664525u + 1013904223u;
      bytes[(seed >> 8) % bytes.size()] = std::uint8_t(seed >> 24);
    }
    try {
      const BinvoxFile f = decode_binvox(bytes, "m");
      EXPECT_EQ(f.volume.voxels.size(), std::size_t{f.volume.size} * f.volume.size * f.volume.size);
    } catch (const ExportError&) {
    }
  }
}

TEST(Binvox, WriteNamesThePathForAVolumeThatIsNotACube) {
  const std::vector<float> values(10, 1.0f);
  try {
    write_binvox("/tmp/never.binvox", values);
    FAIL();
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/tmp/never.binvox: volume of 10 values", 0), 0u) << e.what();
  }
  EXPECT_THROW(read_binvox("/nonexistent/x.binvox"), ExportError);
}

}  // namespace
}  // namespace ptn::out
