#include "trainer/export/npy.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "tests/data/temp_dir.h"
#include "trainer/export/error.h"

namespace ptn::out {
namespace {

std::string header_of(const std::vector<std::uint8_t>& bytes) {
  const std::size_t len = bytes[8] | (std::size_t{bytes[9]} << 8);
  return std::string(bytes.begin() + 10, bytes.begin() + 10 + static_cast<std::ptrdiff_t>(len));
}

// A .npy file with a hand-written header (version 1.0), for the reader's other dtypes and errors.
std::vector<std::uint8_t> handmade(const std::string& header, const std::vector<std::uint8_t>& data) {
  std::string b = std::string("\x93NUMPY\x01", 7) + '\0';
  b += char(header.size() & 0xff), b += char(header.size() >> 8);
  b += header;
  b.append(data.begin(), data.end());
  return std::vector<std::uint8_t>(b.begin(), b.end());
}

TEST(Npy, HeaderIsVersion10AlignedTo64WithTheShape) {
  const std::vector<float> v(2 * 3 * 4, 0.25f);
  const std::size_t shape[3] = {2, 3, 4};
  const auto bytes = encode_npy(v, shape);
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(std::memcmp(bytes.data(), "\x93NUMPY\x01\x00", 8), 0);
  const std::string h = header_of(bytes);
  EXPECT_EQ((10 + h.size()) % 64, 0u);
  EXPECT_EQ(h.back(), '\n');
  EXPECT_EQ(h.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 4), }", 0), 0u) << h;
  EXPECT_EQ(h.find_first_not_of(' ', 62), h.size() - 1);  // only spaces between the dict and '\n'
  EXPECT_EQ(bytes.size(), 10 + h.size() + v.size() * 4);
  // 0.25f is 0x3e800000, stored little-endian.
  const std::uint8_t* d = bytes.data() + 10 + h.size();
  EXPECT_EQ(d[0], 0x00);
  EXPECT_EQ(d[2], 0x80);
  EXPECT_EQ(d[3], 0x3e);
}

TEST(Npy, OneAxisShapeIsAOneElementTuple) {
  const std::vector<float> v = {1, 2, 3, 4, 5};
  const std::size_t shape[1] = {5};
  EXPECT_NE(header_of(encode_npy(v, shape)).find("'shape': (5,), }"), std::string::npos);
}

TEST(Npy, FileRoundTripKeepsShapeAndEveryBit) {
  const data::TempDir dir("ptn_npy");
  std::vector<float> v(3 * 4 * 5);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(float(i)) * 0.5f + 0.5f;
  v[7] = std::nanf(""), v[8] = -INFINITY, v[9] = -0.0f;
  const std::size_t shape[3] = {3, 4, 5};
  write_npy(dir.path / "v.npy", v, shape);
  const NpyArray a = read_npy(dir.path / "v.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{3, 4, 5}));
  ASSERT_EQ(a.values.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.values[i]), std::bit_cast<std::uint32_t>(v[i])) << i;
}

TEST(Npy, ReadsOtherDtypesAndWhitespace) {
  const auto u8 = decode_npy(handmade("{ \"shape\" : (3,) ,'fortran_order':False, 'descr':'|u1'}\n", {0, 7, 255}), "u");
  EXPECT_EQ(u8.values, (std::vector<float>{0, 7, 255}));
  const auto b1 = decode_npy(handmade("{'descr': '|b1', 'fortran_order': False, 'shape': (2, 1), }", {0, 3}), "b");
  EXPECT_EQ(b1.values, (std::vector<float>{0, 1}));
  std::vector<std::uint8_t> f8(8);
  const auto bits = std::bit_cast<std::uint64_t>(-1.5);
  for (int i = 0; i < 8; ++i) f8[std::size_t(i)] = std::uint8_t(bits >> (8 * i));
  const auto d = decode_npy(handmade("{'descr': '<f8', 'fortran_order': False, 'shape': (), }", f8), "d");
  EXPECT_TRUE(d.shape.empty());
  EXPECT_EQ(d.values, (std::vector<float>{-1.5f}));
}

TEST(Npy, RejectsMalformedFilesWithOneLineNamingThem) {
  const std::string ok = "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }";
  const std::vector<std::uint8_t> eight(8, 0);
  const std::vector<std::pair<std::vector<std::uint8_t>, std::string>> cases = {
      {{}, "magic"},
      {{'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0}, "magic"},
      {handmade(ok, std::vector<std::uint8_t>(7, 0)), "needs 8 data bytes, the file has 7"},
      {handmade(ok, std::vector<std::uint8_t>(12, 0)), "needs 8"},
      {handmade("{'descr': '<f4', 'fortran_order': True, 'shape': (2,), }", eight), "Fortran"},
      {handmade("{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }", eight), "dtype"},
      {handmade("{'descr': '<f4', 'fortran_order': False, 'shape': (4000000000, 4000000000, 4000000000), }", eight),
       "more data"},
      {handmade("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999999,), }", eight), "large"},
      {handmade("{'descr': '<f4', 'fortran_order': False}", eight), "needs descr"},
      {handmade("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (2,)}", eight), "twice"},
      {handmade("{'descr': '<f4', 'fortran_order': Maybe, 'shape': (2,)}", eight), "True or False"},
      {handmade("{'descr': '<f4', 'fortran_order': False, 'shape': (2,)} x", eight), "after"},
      {handmade("{'descr': '<f4, 'fortran_order': False, 'shape': (2,)}", eight), "header"},
  };
  for (const auto& [bytes, why] : cases) {
    try {
      decode_npy(bytes, "bad.npy");
      ADD_FAILURE() << "accepted, expected: " << why;
    } catch (const ExportError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("bad.npy: ", 0), 0u) << what;
      EXPECT_NE(what.find(why), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  auto huge_len = handmade(ok, eight);
  huge_len[8] = 0xff, huge_len[9] = 0xff;
  EXPECT_THROW(decode_npy(huge_len, "x"), ExportError);
}

TEST(Npy, EveryTruncationAndManyMutationsFailCleanly) {
  std::vector<float> v(24, 0.5f);
  const std::size_t shape[3] = {2, 3, 4};
  const auto good = encode_npy(v, shape);
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_THROW(decode_npy(std::span(good).first(n), "t"), ExportError) << n;
  std::uint32_t seed = 12345;
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    auto bytes = good;
    for (int k = 0; k < 3; ++k) {
      seed = seed * 1664525u + 1013904223u;
      bytes[(seed >> 8) % bytes.size()] = std::uint8_t(seed >> 24);
    }
    try {
      const NpyArray a = decode_npy(bytes, "m");
      std::size_t count = 1;
      for (auto n : a.shape) count *= n;
      EXPECT_EQ(count, a.values.size());
      ++accepted;
    } catch (const ExportError&) {
    }
  }
  EXPECT_GT(accepted, 0);  // mutations of the data leave a valid file
}

TEST(Npy, WriteRejectsAShapeThatDoesNotMatch) {
  const std::vector<float> v(10);
  const std::size_t shape[2] = {3, 3};
  try {
    write_npy("/tmp/never.npy", v, shape);
    FAIL();
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/never.npy: shape (3, 3) holds 9 values, given 10"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_npy("/nonexistent/x.npy"), ExportError);
}

}  // namespace
}  // namespace ptn::out
