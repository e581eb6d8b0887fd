#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/checkpoint/helpers.h"
#include "trainer/checkpoint/tensor.h"
#include "trainer/checkpoint/text.h"

namespace ptn::ckpt {
namespace {

using test::bits_to_float;
using test::expect_error;
using test::float_bits;

// Bit patterns a float round trip must keep: NaN payloads (quiet and signalling, both signs),
// signed zeros, denormals, infinities, extremes.
const std::vector<std::uint32_t> kSpecialBits = {
    0x7FC00000u, 0x7FC00001u, 0xFFC12345u, 0x7F800001u, 0xFFBFFFFFu, 0x00000000u, 0x80000000u,
    0x00000001u, 0x807FFFFFu, 0x00400000u, 0x7F800000u, 0xFF800000u, 0x7F7FFFFFu, 0x3F800000u,
};

TEST(CheckpointTensor, F32RoundTripIsBitExact) {
  std::vector<float> values;
  for (const std::uint32_t b : kSpecialBits) values.push_back(bits_to_float(b));
  const TensorData t = TensorData::from_f32(values, {2, 7});
  EXPECT_EQ(t.dtype, "F32");
  EXPECT_EQ(t.shape, (std::vector<std::uint64_t>{2, 7}));
  ASSERT_EQ(t.bytes.size(), 4 * values.size());
  const std::vector<float> back = t.to_f32();
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(float_bits(back[i]), kSpecialBits[i]) << i;
}

TEST(CheckpointTensor, BytesAreLittleEndian) {
  const float one = 1.0f;
  EXPECT_EQ(TensorData::from_f32({&one, 1}, {}).bytes, (std::vector<std::uint8_t>{0x00, 0x00, 0x80, 0x3F}));
  const std::uint64_t v[2] = {0x0102030405060708ull, std::numeric_limits<std::uint64_t>::max()};
  const TensorData t = TensorData::from_u64(v, {2});
  EXPECT_EQ(t.dtype, "U64");
  EXPECT_EQ(t.bytes, (std::vector<std::uint8_t>{8, 7, 6, 5, 4, 3, 2, 1, 255, 255, 255, 255, 255, 255, 255, 255}));
  EXPECT_EQ(t.to_u64(), (std::vector<std::uint64_t>{v[0], v[1]}));
}

TEST(CheckpointTensor, ScalarAndEmptyShapes) {
  const float x = 2.5f;
  EXPECT_EQ(TensorData::from_f32({&x, 1}, {}).to_f32(), std::vector<float>{2.5f});
  const TensorData empty = TensorData::from_f32({}, {3, 0, 2});
  EXPECT_TRUE(empty.bytes.empty());
  EXPECT_TRUE(empty.to_f32().empty());
}

TEST(CheckpointTensor, ShapeMustMatchTheValues) {
  const std::vector<float> six(6, 1.0f);
  expect_error([&] { TensorData::from_f32(six, {2, 2}); }, {"shape [2, 2]", "6 values"});
  expect_error([&] { TensorData::from_u64(std::vector<std::uint64_t>(3), {}); }, {"U64", "shape []", "3 values"});
}

TEST(CheckpointTensor, ReadingChecksDtypeAndSize) {
  const std::uint64_t one = 1;
  const TensorData u = TensorData::from_u64({&one, 1}, {1});
  expect_error([&] { u.to_f32(); }, {"'U64'", "expected F32"});
  TensorData f = TensorData::from_f32(std::vector<float>(4), {4});
  expect_error([&] { f.to_u64(); }, {"'F32'", "expected U64"});
  f.bytes.pop_back();
  expect_error([&] { f.to_f32(); }, {"shape [4]", "15 bytes"});
}

TEST(CheckpointTensor, ElementCountOverflowsLikeTheReference) {
  EXPECT_EQ(element_count(std::vector<std::uint64_t>{}), 1u);
  EXPECT_EQ(element_count(std::vector<std::uint64_t>{3, 4, 5}), 60u);
  EXPECT_EQ(element_count(std::vector<std::uint64_t>{0, 1ull << 40, 1ull << 40}), 0u);
  // Multiplied left to right: the overflow comes before the zero.
  EXPECT_FALSE(element_count(std::vector<std::uint64_t>{1ull << 40, 1ull << 40, 0}).has_value());
  EXPECT_FALSE(element_count(std::vector<std::uint64_t>{1ull << 32, 1ull << 32}).has_value());
  EXPECT_EQ(element_count(std::vector<std::uint64_t>{1ull << 32, (1ull << 32) - 1}), (1ull << 32) * ((1ull << 32) - 1));
}

TEST(CheckpointTensor, CheckTensorNamesTheProblem) {
  TensorData t{"F17", {2}, std::vector<std::uint8_t>(8)};
  expect_error([&] { check_tensor(t, "f: tensor 'w'"); }, {"f: tensor 'w'", "unknown dtype 'F17'", "F32"});
  t.dtype = "F64";
  expect_error([&] { check_tensor(t, "w"); }, {"shape [2] of F64 needs 16 bytes", "has 8"});
  t.bytes.resize(16);
  EXPECT_NO_THROW(check_tensor(t, "w"));
  t.shape = {1ull << 62};
  t.bytes.clear();
  expect_error([&] { check_tensor(t, "w"); }, {"overflows"});
}

TEST(CheckpointTensor, CheckpointAccessors) {
  Checkpoint c;
  c.tensors["w"] = TensorData::from_f32(std::vector<float>{1, 2, 3, 4, 5, 6}, {2, 3});
  const std::uint64_t step = 42;
  c.tensors["step"] = TensorData::from_u64({&step, 1}, {});
  c.metadata["format"] = "ptn";
  EXPECT_EQ(c.f32("w"), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(c.f32("w", std::vector<std::uint64_t>{2, 3}).size(), 6u);
  EXPECT_EQ(c.u64("step"), std::vector<std::uint64_t>{42});
  EXPECT_EQ(c.meta("format"), "ptn");
  expect_error([&] { c.f32("w", std::vector<std::uint64_t>{3, 2}); }, {"'w'", "shape [2, 3]", "expected [3, 2]"});
  expect_error([&] { c.f32("nope"); }, {"no tensor 'nope'"});
  expect_error([&] { c.u64("w"); }, {"tensor 'w'", "expected U64"});
  expect_error([&] { c.meta("lr"); }, {"no metadata 'lr'"});
}

TEST(CheckpointText, QuotedKeepsMessagesOnOneLine) {
  EXPECT_EQ(quote_name("enc.conv1.w"), "'enc.conv1.w'");
  EXPECT_EQ(quote_name("a\nb\\c'd"), "'a\\x0Ab\\x5Cc\\x27d'");
  EXPECT_EQ(quote_name("\xC3\xA9t\xC3\xA9"), "'\xC3\xA9t\xC3\xA9'");  // valid UTF-8 is kept
  EXPECT_EQ(quote_name("\xFF"
                       "a"),
            "'\\xFFa'");  // invalid UTF-8 is escaped
  const std::string q = quote_name(std::string(1000, 'x'));
  EXPECT_EQ(q, "'" + std::string(80, 'x') + "...'");
}

TEST(CheckpointText, Utf8Validation) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("plain"));
  EXPECT_TRUE(valid_utf8("\xE2\x82\xAC \xF0\x9F\x98\x80 \xF4\x8F\xBF\xBF"));
  EXPECT_FALSE(valid_utf8("\xC0\x80"));          // overlong NUL
  EXPECT_FALSE(valid_utf8("\xE0\x80\xAF"));      // overlong '/'
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));      // surrogate
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(valid_utf8("\xE2\x82"));          // truncated
  EXPECT_FALSE(valid_utf8("\x80"));              // lone continuation
}

TEST(CheckpointText, ShapeText) {
  EXPECT_EQ(shape_text(std::vector<std::uint64_t>{}), "[]");
  EXPECT_EQ(shape_text(std::vector<std::uint64_t>{1, 2}), "[1, 2]");
  EXPECT_EQ(shape_text(std::vector<std::uint64_t>(20, 1)), "[1, 1, 1, 1, 1, 1, 1, 1, ... (20 dimensions)]");
}

}  // namespace
}  // namespace ptn::ckpt
