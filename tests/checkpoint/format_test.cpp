#include <gtest/gtest.h>

#include <random>

#include "tests/checkpoint/helpers.h"
#include "trainer/checkpoint/dtype.h"
#include "trainer/checkpoint/safetensors.h"

namespace ptn::ckpt {
namespace {

using test::bits_to_float;
using test::expect_error;
using test::file_of;
using test::float_bits;
using test::to_bytes;
using test::with_length;

// A file laid out by hand from the format: N = 208 (0xD0) as 8 little-endian bytes, 203 bytes
// of compact JSON and 5 spaces, then U64 'a' (8 bytes), F32 'b' (8), U8 'm' (3), in the
// reference writer's order (descending alignment, then name).
std::vector<std::uint8_t> golden_file() {
  std::vector<std::uint8_t> f = {0xD0, 0, 0, 0, 0, 0, 0, 0};
  const std::string header = R"({"__metadata__":{"format":"pt","step":"7"},)"
                             R"("a":{"dtype":"U64","shape":[],"data_offsets":[0,8]},)"
                             R"("b":{"dtype":"F32","shape":[2],"data_offsets":[8,16]},)"
                             R"("m":{"dtype":"U8","shape":[3],"data_offsets":[16,19]}})"
                             "     ";
  f.insert(f.end(), header.begin(), header.end());
  const std::vector<std::uint8_t> data = {
      0x05, 0,    0,    0,    0, 0, 0, 0,  // a = 5
      0x00, 0x00, 0x80, 0x3F,              // b[0] = 1.0f
      0x00, 0x00, 0x00, 0xC0,              // b[1] = -2.0f
      0x01, 0x02, 0x03,                    // m
  };
  f.insert(f.end(), data.begin(), data.end());
  return f;
}

Checkpoint golden_checkpoint() {
  Checkpoint c;
  const std::uint64_t five = 5;
  c.tensors["a"] = TensorData::from_u64({&five, 1}, {});
  c.tensors["b"] = TensorData::from_f32(std::vector<float>{1.0f, -2.0f}, {2});
  c.tensors["m"] = TensorData{"U8", {3}, {1, 2, 3}};
  c.metadata = {{"format", "pt"}, {"step", "7"}};
  return c;
}

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.metadata, b.metadata);
  ASSERT_EQ(a.tensors.size(), b.tensors.size());
  for (const auto& [name, t] : a.tensors) {
    ASSERT_EQ(b.tensors.count(name), 1u) << name;
    const TensorData& u = b.tensors.at(name);
    EXPECT_EQ(t.dtype, u.dtype) << name;
    EXPECT_EQ(t.shape, u.shape) << name;
    EXPECT_EQ(t.bytes, u.bytes) << name;
  }
}

TEST(CheckpointFormat, GoldenFileParses) {
  ASSERT_EQ(golden_file().size(), 8u + 208u + 19u);
  const Checkpoint c = parse_checkpoint(golden_file(), "golden");
  EXPECT_EQ(c.metadata, (std::map<std::string, std::string>{{"format", "pt"}, {"step", "7"}}));
  ASSERT_EQ(c.tensors.size(), 3u);
  EXPECT_EQ(c.u64("a"), std::vector<std::uint64_t>{5});
  EXPECT_TRUE(c.tensor("a").shape.empty());
  EXPECT_EQ(c.f32("b", std::vector<std::uint64_t>{2}), (std::vector<float>{1.0f, -2.0f}));
  EXPECT_EQ(c.tensor("m").dtype, "U8");
  EXPECT_EQ(c.tensor("m").bytes, (std::vector<std::uint8_t>{1, 2, 3}));
}

TEST(CheckpointFormat, WriterReproducesTheGoldenFile) {
  EXPECT_EQ(encode_checkpoint(golden_checkpoint(), "golden"), golden_file());
}

// Byte layouts the reference implementation's own tests pin down, so the writer matches it.
TEST(CheckpointFormat, WriterMatchesTheReferenceLayouts) {
  Checkpoint empty;
  EXPECT_EQ(encode_checkpoint(empty, "x"), with_length("{}      ", 8));
  empty.metadata["framework"] = "pt";
  EXPECT_EQ(encode_checkpoint(empty, "x"), with_length(R"({"__metadata__":{"framework":"pt"}})"
                                                       "     ",
                                                       40));

  Checkpoint one;
  one.tensors["attn.0"] = TensorData::from_f32(std::vector<float>{0, 1, 2, 3, 4, 5}, {1, 2, 3});
  std::vector<std::uint8_t> expected =
      with_length(R"({"attn.0":{"dtype":"F32","shape":[1,2,3],"data_offsets":[0,24]}})", 64);
  for (const float v : {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f}) {
    const std::uint32_t b = float_bits(v);
    for (int i = 0; i < 4; ++i) expected.push_back(static_cast<std::uint8_t>(b >> (8 * i)));
  }
  EXPECT_EQ(encode_checkpoint(one, "x"), expected);
}

// Every dtype, a scalar, an empty tensor, odd sizes, special floats and odd metadata.
Checkpoint varied_checkpoint() {
  Checkpoint c;
  std::vector<float> special;
  for (const std::uint32_t b :
       {0x7FC00001u, 0xFFC12345u, 0x7F800001u, 0x80000000u, 0x00000001u, 0x807FFFFFu, 0x7F800000u, 0x00000000u})
    special.push_back(bits_to_float(b));
  c.tensors["enc.conv1.w"] = TensorData::from_f32(special, {2, 2, 2});
  const std::uint64_t steps[3] = {0, 1234567, UINT64_MAX};
  c.tensors["adam.step"] = TensorData::from_u64(steps, {3});
  c.tensors["scalar"] = TensorData::from_f32(std::vector<float>{-0.0f}, {});
  c.tensors["empty"] = TensorData::from_f32({}, {0, 5});
  std::mt19937 rng(7);
  for (const char* dtype : {"F64", "F16", "BF16", "I64", "I32", "U32", "U8", "I8", "BOOL"}) {
    const std::size_t size = find_dtype(dtype)->size;
    TensorData t{dtype, {3, 1}, std::vector<std::uint8_t>(3 * size)};
    for (auto& b : t.bytes) b = static_cast<std::uint8_t>(rng());
    c.tensors[std::string("t.") + dtype] = std::move(t);
  }
  c.tensors["\xC3\xA9t\xC3\xA9 \"quoted\" \\ \t"] = TensorData{"U8", {1}, {9}};
  c.metadata = {{"config", R"({"lr": 0.001, "batch": 32})"}, {"empty", ""}, {"unicode", "\xE2\x82\xAC\n"}};
  return c;
}

TEST(CheckpointFormat, RoundTripKeepsEveryBit) {
  const Checkpoint c = varied_checkpoint();
  const std::vector<std::uint8_t> bytes = encode_checkpoint(c, "rt");
  const Checkpoint back = parse_checkpoint(bytes, "rt");
  expect_same(c, back);
  const std::vector<float> w = back.f32("enc.conv1.w");
  EXPECT_EQ(float_bits(w[0]), 0x7FC00001u);
  EXPECT_EQ(float_bits(w[2]), 0x7F800001u);
  EXPECT_EQ(float_bits(w[4]), 0x00000001u);
  EXPECT_EQ(float_bits(back.f32("scalar")[0]), 0x80000000u);
  EXPECT_EQ(encode_checkpoint(back, "rt"), bytes);  // deterministic, and stable through a reload
}

TEST(CheckpointFormat, HeaderIsCompactPaddedAndAligned) {
  const Checkpoint c = varied_checkpoint();
  const EncodedHeader h = encode_header(c, "h");
  const std::uint64_t n = h.prefix.size() - 8;
  EXPECT_EQ(n % 8, 0u);
  std::uint64_t stored = 0;
  for (int i = 7; i >= 0; --i) stored = (stored << 8) | h.prefix[static_cast<std::size_t>(i)];
  EXPECT_EQ(stored, n);
  EXPECT_EQ(h.prefix[8], '{');
  const std::string json(h.prefix.begin() + 8, h.prefix.end());
  const std::size_t close = json.find_last_of('}');
  EXPECT_EQ(json.find_first_not_of(' ', close + 1), std::string::npos);  // only spaces after the JSON
  EXPECT_LT(json.size() - close - 1, 8u);
  EXPECT_EQ(json.rfind(R"({"__metadata__":{)", 0), 0u);
  EXPECT_NE(json.find(R"(,"adam.step":{"dtype":"U64","shape":[3],"data_offsets":[0,24]},)"),
            std::string::npos);  // compact, fields in the reference order
  // Data order: 8-byte dtypes first, then 4, 2, 1, by name within a dtype; so each tensor's
  // absolute offset is a multiple of its element size.
  std::vector<std::string> order;
  std::uint64_t offset = h.prefix.size();
  for (const TensorData* t : h.order) {
    order.push_back(t->dtype);
    EXPECT_EQ(offset % find_dtype(t->dtype)->size, 0u) << t->dtype;
    offset += t->bytes.size();
  }
  EXPECT_EQ(order, (std::vector<std::string>{"U64", "I64", "F64", "F32", "F32", "F32", "U32", "I32", "BF16", "F16",
                                             "I8", "U8", "U8", "BOOL"}));
  EXPECT_EQ(offset - h.prefix.size(), h.data_bytes);
}

TEST(CheckpointFormat, ReaderAcceptsOtherValidLayouts) {
  // Unpadded header, tensors out of offset order, whitespace and newlines, no metadata.
  const std::string header =
      "{\n  \"z\": {\"data_offsets\": [0, 2], \"shape\": [2], \"dtype\": \"I8\"},\n"
      "  \"a\": {\"dtype\": \"U8\", \"shape\": [1], \"data_offsets\": [2, 3]}\n}\t\r\n ";
  const Checkpoint c = parse_checkpoint(file_of(header, {0xFF, 0x01, 0x07}), "other");
  EXPECT_TRUE(c.metadata.empty());
  EXPECT_EQ(c.tensor("z").bytes, (std::vector<std::uint8_t>{0xFF, 0x01}));
  EXPECT_EQ(c.tensor("a").bytes, (std::vector<std::uint8_t>{0x07}));
  // Empty metadata, empty tensors at shared offsets, and no data at all.
  const Checkpoint e =
      parse_checkpoint(file_of(R"({"__metadata__":{},"x":{"dtype":"F32","shape":[0],"data_offsets":[0,0]},)"
                               R"("y":{"dtype":"F64","shape":[2,0],"data_offsets":[0,0]}})"),
                       "empty");
  EXPECT_EQ(e.tensors.size(), 2u);
  EXPECT_TRUE(e.tensor("y").bytes.empty());
  EXPECT_TRUE(parse_checkpoint(file_of("{}"), "none").tensors.empty());
}

TEST(CheckpointFormat, WriterRejectsBadCheckpoints) {
  Checkpoint c;
  c.tensors["w"] = TensorData{"F32", {2}, std::vector<std::uint8_t>(7)};
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"out.st: tensor 'w'", "needs 8 bytes", "has 7"});
  c.tensors["w"] = TensorData{"f32", {}, std::vector<std::uint8_t>(4)};
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"unknown dtype 'f32'"});
  c.tensors.clear();
  c.tensors["__metadata__"] = TensorData{"U8", {}, {1}};
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"reserved"});
  c.tensors.clear();
  c.tensors[""] = TensorData{"U8", {}, {1}};
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"empty name"});
  c.tensors.clear();
  c.tensors["bad\xFF"] = TensorData{"U8", {}, {1}};
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"not valid UTF-8", "\\xFF"});
  c.tensors.clear();
  c.metadata["k"] = "\xC0\x80";
  expect_error([&] { encode_checkpoint(c, "out.st"); }, {"metadata 'k'", "not valid UTF-8"});
}

}  // namespace
}  // namespace ptn::ckpt
