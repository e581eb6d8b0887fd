#include <gtest/gtest.h>

#include <random>

#include "tests/checkpoint/helpers.h"
#include "trainer/checkpoint/safetensors.h"

namespace ptn::ckpt {
namespace {

using test::expect_error;
using test::file_of;
using test::with_length;

// A header of one tensor entry `t` = `entry` (the text between the braces).
std::vector<std::uint8_t> one(const std::string& entry, std::size_t data_bytes) {
  return file_of(R"({"t":{)" + entry + "}}", std::vector<std::uint8_t>(data_bytes, 0xAB));
}

Checkpoint small_checkpoint() {
  Checkpoint c;
  c.tensors["w"] = TensorData::from_f32(std::vector<float>{1.5f, -2.0f, 3.25f}, {3});
  const std::uint64_t step = 9;
  c.tensors["step"] = TensorData::from_u64({&step, 1}, {});
  c.tensors["flags"] = TensorData{"BOOL", {2}, {1, 0}};
  c.metadata["run"] = "chairs";
  return c;
}

TEST(CheckpointCorrupt, EveryTruncationIsRejected) {
  const std::vector<std::uint8_t> full = encode_checkpoint(small_checkpoint(), "small");
  ASSERT_NO_THROW(parse_checkpoint(full, "small"));
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::string what =
        expect_error([&] { parse_checkpoint(std::span(full).first(n), "cut.safetensors"); }, {"cut.safetensors: "});
    if (n < 8) {
      EXPECT_NE(what.find("too short"), std::string::npos) << what;
    } else if (n < full.size() - 22) {
      EXPECT_NE(what.find("runs past the end"), std::string::npos) << n << ": " << what;
    } else {
      EXPECT_NE(what.find("run past the"), std::string::npos) << n << ": " << what;
    }
  }
  std::vector<std::uint8_t> longer = full;
  longer.push_back(0);
  expect_error([&] { parse_checkpoint(longer, "long"); }, {"last 1 of the 23 data bytes belong to no tensor"});
}

TEST(CheckpointCorrupt, HeaderLength) {
  expect_error([&] { parse_checkpoint(with_length("{}", UINT64_MAX), "f"); },
               {"f: header length 18446744073709551615", "exceeds the limit of 100000000"});
  expect_error([&] { parse_checkpoint(with_length("{}", 100'000'001), "f"); }, {"exceeds the limit"});
  expect_error([&] { parse_checkpoint(with_length("{}", 3), "f"); },
               {"header length 3 runs past the end of the 10-byte"});
  expect_error([&] { parse_checkpoint(with_length("{}", 0), "f"); }, {"does not start with '{'"});
  expect_error([&] { parse_checkpoint(file_of(" {}"), "f"); }, {"does not start with '{'"});
  expect_error([&] { parse_checkpoint(file_of("[]"), "f"); }, {"does not start with '{'"});
}

TEST(CheckpointCorrupt, BadJson) {
  expect_error([&] { parse_checkpoint(file_of(R"({"t":)"), "f"); }, {"f: header is not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of(R"({"t":{}} x)"), "f"); }, {"not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of(std::string("{}\0\0\0", 5)), "f"); }, {"NUL byte at header offset 2"});
  expect_error([&] { parse_checkpoint(file_of(std::string("{}") + '\0'), "f"); }, {"not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of("{\"\xFF\":1}"), "f"); }, {"not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of("{\"a\n\":1}"), "f"); }, {"not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of(R"({/*c*/})"), "f"); }, {"not valid JSON"});
  expect_error([&] { parse_checkpoint(file_of(R"({"t":{"shape":[[[1]]]}})"), "f"); }, {"nests deeper", "'t'"});
  expect_error([&] { parse_checkpoint(file_of(R"({"t":)" + std::string(100000, '[')), "f"); }, {"nests deeper"});
  expect_error([&] { parse_checkpoint(file_of(R"({"t":[1]})"), "f"); }, {"tensor 't': entry is array"});
}

TEST(CheckpointCorrupt, DuplicateKeys) {
  const std::string t = R"({"dtype":"U8","shape":[1],"data_offsets":[0,1]})";
  expect_error([&] { parse_checkpoint(file_of(R"({"t":)" + t + R"(,"t":)" + t + "}", {1}), "f"); },
               {"duplicate key 't' in the header"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","dtype":"I8","shape":[1],"data_offsets":[0,1])", 1), "f"); },
               {"duplicate key 'dtype' in the entry of 't'"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":{"a":"1","a":"2"}})"), "f"); },
               {"duplicate key 'a' in the entry of '__metadata__'"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":{},"__metadata__":{}})"), "f"); },
               {"duplicate key '__metadata__'"});
}

TEST(CheckpointCorrupt, Dtypes) {
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F31","shape":[1],"data_offsets":[0,4])", 4), "f"); },
               {"f: tensor 't': unknown dtype 'F31'", "F32 F64"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"f32","shape":[1],"data_offsets":[0,4])", 4), "f"); },
               {"unknown dtype 'f32'"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":32,"shape":[1],"data_offsets":[0,4])", 4), "f"); },
               {"dtype is number, expected a string"});
}

TEST(CheckpointCorrupt, Shapes) {
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F32","shape":[2],"data_offsets":[0,4])", 4), "f"); },
               {"shape [2] of F32 needs 8 bytes, data_offsets [0, 4] hold 4"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F32","shape":[-1],"data_offsets":[0,4])", 4), "f"); },
               {"shape has -1, expected integers >= 0"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F32","shape":[1.0],"data_offsets":[0,4])", 4), "f"); },
               {"shape has 1.0"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F32","shape":["1"],"data_offsets":[0,4])", 4), "f"); },
               {"shape has \"1\""});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"F32","shape":1,"data_offsets":[0,4])", 4), "f"); },
               {"shape is number, expected an array"});
  expect_error(
      [&] {
        parse_checkpoint(one(R"("dtype":"U8","shape":[4294967296,4294967296,4294967296],"data_offsets":[0,0])", 0),
                         "f");
      },
      {"overflows 64 bits"});
  expect_error(
      [&] { parse_checkpoint(one(R"("dtype":"U8","shape":[99999999999999999999],"data_offsets":[0,1])", 1), "f"); },
      {"expected integers >= 0"});
  expect_error(
      [&] { parse_checkpoint(one(R"("dtype":"F64","shape":[2305843009213693952],"data_offsets":[0,0])", 0), "f"); },
      {"overflows 64 bits"});
}

TEST(CheckpointCorrupt, Offsets) {
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[4],"data_offsets":[0,4])", 3), "f"); },
               {"data_offsets [0, 4] run past the 3-byte data section"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[0],"data_offsets":[4,0])", 4), "f"); },
               {"end before they begin"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1],"data_offsets":[0,1,2])", 1), "f"); },
               {"data_offsets is [0,1,2], expected [begin, end]"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1],"data_offsets":[-1,0])", 1), "f"); },
               {"expected [begin, end]"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1],"data_offsets":"0,1")", 1), "f"); },
               {"expected [begin, end]"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1],"data_offsets":[1,2])", 2), "f"); },
               {"data bytes 0..1 belong to no tensor (gap before 't')"});
  const auto two = [](const std::string& a, const std::string& b, std::size_t n) {
    return file_of(R"({"a":{"dtype":"U8","shape":[2],"data_offsets":)" + a + R"(},"b":{"dtype":"U8","shape":[2],)" +
                       R"("data_offsets":)" + b + "}}",
                   std::vector<std::uint8_t>(n));
  };
  EXPECT_NO_THROW(parse_checkpoint(two("[2,4]", "[0,2]", 4), "f"));
  expect_error([&] { parse_checkpoint(two("[0,2]", "[1,3]", 3), "f"); },
               {"tensor 'b' at bytes 1..3 overlaps tensor 'a' at 0..2"});
  expect_error([&] { parse_checkpoint(two("[0,2]", "[0,2]", 2), "f"); }, {"overlaps"});
  expect_error([&] { parse_checkpoint(two("[0,2]", "[3,5]", 5), "f"); }, {"data bytes 2..3 belong to no tensor"});
  expect_error([&] { parse_checkpoint(two("[0,2]", "[2,4]", 6), "f"); }, {"last 2 of the 6 data bytes"});
  expect_error([&] { parse_checkpoint(file_of("{}", {1}), "f"); }, {"last 1 of the 1 data bytes"});
}

TEST(CheckpointCorrupt, EntriesAndMetadata) {
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1])", 1), "f"); },
               {"tensor 't': no 'data_offsets'"});
  expect_error([&] { parse_checkpoint(one(R"("dtype":"U8","shape":[1],"data_offsets":[0,1],"x":0)", 1), "f"); },
               {"unknown field 'x'"});
  expect_error([&] { parse_checkpoint(file_of(R"({"":{"dtype":"U8","shape":[1],"data_offsets":[0,1]}})", {1}), "f"); },
               {"empty name"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":{"a":1}})"), "f"); },
               {"metadata 'a' is number, expected a string"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":{"a":null}})"), "f"); }, {"metadata 'a' is null"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":{"a":{}}})"), "f"); }, {"metadata 'a' is object"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":["a"]})"), "f"); }, {"__metadata__ is array"});
  expect_error([&] { parse_checkpoint(file_of(R"({"__metadata__":null})"), "f"); }, {"__metadata__ is null"});
  // A hostile name stays on one line and short.
  const std::string what = expect_error(
      [&] { parse_checkpoint(file_of("{\"" + std::string(500, 'n') + "\\n\":[]}"), "f"); }, {"entry is array"});
  EXPECT_LT(what.size(), 200u);
}

// Random damage to a valid file only ever gives a CheckpointError (or, where the damage
// lands in tensor bytes, a valid checkpoint that re-encodes cleanly).
TEST(CheckpointCorrupt, RandomMutationsOnlyThrowCheckpointError) {
  const std::vector<std::uint8_t> base = encode_checkpoint(small_checkpoint(), "m");
  const std::size_t header_end = base.size() - 22;  // 22 bytes of tensor data
  std::mt19937_64 rng(20240611);
  const std::string interesting = "{}[],:\"0123456789-.e \\u";
  int parsed = 0, rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    std::vector<std::uint8_t> f = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits && !f.empty(); ++k) {
      // Mostly inside the header, where the structure is.
      const std::size_t pos = rng() % 4 != 0 ? rng() % std::min(f.size(), header_end) : rng() % f.size();
      switch (rng() % 6) {
        case 0: f[pos] = static_cast<std::uint8_t>(rng()); break;
        case 1: f[pos] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
        case 2: f[pos] = static_cast<std::uint8_t>(interesting[rng() % interesting.size()]); break;
        case 3: f.erase(f.begin() + static_cast<std::ptrdiff_t>(pos)); break;
        case 4: f.insert(f.begin() + static_cast<std::ptrdiff_t>(pos), interesting[rng() % interesting.size()]); break;
        default: f.resize(pos); break;
      }
    }
    try {
      const Checkpoint c = parse_checkpoint(f, "mutant");
      ++parsed;
      ASSERT_NO_THROW(parse_checkpoint(encode_checkpoint(c, "again"), "again")) << i;
    } catch (const CheckpointError& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("mutant: ", 0), 0u) << e.what();
      ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "mutation " << i << " threw a foreign exception: " << e.what();
    }
  }
  EXPECT_GT(rejected, 4000);
  EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace ptn::ckpt
