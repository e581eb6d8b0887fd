// Buffers: round trips of odd sizes through mapped memory and through staging,
// block sub-allocation, and the out-of-memory error.
#include <cstring>
#include <random>

#include "runtime/error.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> v(n);
  std::mt19937 rng(seed);
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}

void round_trip(rt::Context& ctx, std::size_t size) {
  rt::Buffer buf = ctx.buffer(size, rt::MemoryKind::Device, "odd");
  const auto data = pattern(size, static_cast<std::uint32_t>(size));
  ctx.upload(buf, data.data());
  std::vector<std::uint8_t> back(size);
  ctx.download(buf, back.data());
  EXPECT_EQ(back, data) << "size " << size;

  // A sub-range at an odd offset leaves the bytes around it alone.
  if (size >= 8) {
    const auto patch = pattern(size - 5, 7);
    ctx.upload(buf.view(3, size - 5), patch.data());
    ctx.download(buf, back.data());
    EXPECT_TRUE(std::equal(back.begin(), back.begin() + 3, data.begin()));
    EXPECT_TRUE(std::equal(back.begin() + 3, back.end() - 2, patch.begin()));
    EXPECT_TRUE(std::equal(back.end() - 2, back.end(), data.end() - 2));
  }
}

const std::size_t kOddSizes[] = {1, 3, 4, 7, 1000, 4099, 65537, (3u << 20) + 5};

TEST_F(VkTest, RoundTripOddSizesMapped) {
  for (std::size_t size : kOddSizes) round_trip(ctx(), size);
}

TEST(Buffer, RoundTripOddSizesThroughStaging) {
  rt::ContextOptions o;
  o.validation = true;
  o.map_device_memory = false;  // a discrete GPU's path, on lavapipe too
  rt::Context ctx(o);
  rt::Buffer probe = ctx.buffer(16, rt::MemoryKind::Device, "probe");
  ASSERT_EQ(probe.mapped(), nullptr);
  for (std::size_t size : kOddSizes) round_trip(ctx, size);
  EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
}

TEST_F(VkTest, SmallBuffersShareBlocks) {
  const rt::MemoryUsage before = ctx().memory_usage();
  {
    std::vector<rt::Buffer> many;
    for (int i = 0; i < 1000; ++i) many.push_back(ctx().buffer(4096 + i, rt::MemoryKind::Device, "small"));
    const rt::MemoryUsage during = ctx().memory_usage();
    EXPECT_LE(during.allocations, before.allocations + 1u) << "1000 buffers of 4 KiB fit in one 64 MiB block";
    EXPECT_GE(during.in_use, before.in_use + 1000u * 4096u);
  }
  EXPECT_EQ(ctx().memory_usage().in_use, before.in_use);
}

TEST_F(VkTest, LargeBufferGetsItsOwnAllocationAndReturnsIt) {
  const rt::MemoryUsage before = ctx().memory_usage();
  {
    rt::Buffer big = ctx().buffer(VkDeviceSize{48} << 20, rt::MemoryKind::Device, "big");
    EXPECT_EQ(ctx().memory_usage().allocations, before.allocations + 1);
  }
  EXPECT_EQ(ctx().memory_usage().allocations, before.allocations);
  EXPECT_EQ(ctx().memory_usage().in_use, before.in_use);
}

TEST_F(VkTest, FreedRangesAreReused) {
  rt::Buffer a = ctx().buffer(1 << 20, rt::MemoryKind::Device, "a");
  const auto reserved = ctx().memory_usage().reserved;
  for (int i = 0; i < 200; ++i) {
    rt::Buffer b = ctx().buffer(8 << 20, rt::MemoryKind::Device, "b");
    rt::Buffer c = ctx().buffer((i % 7 + 1) << 10, rt::MemoryKind::Device, "c");
  }
  EXPECT_EQ(ctx().memory_usage().reserved, reserved);
}

TEST_F(VkTest, OutOfMemoryNamesTheAmounts) {
  try {
    rt::Buffer huge = ctx().buffer(VkDeviceSize{1} << 40, rt::MemoryKind::Device, "huge");
    FAIL() << "a 1 TiB buffer was allocated";
  } catch (const rt::OutOfMemoryError& e) {
    EXPECT_NE(std::string(e.what()).find("asked for 1.0 TiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the largest heap holds"), std::string::npos) << e.what();
  }
}

TEST_F(VkTest, ViewOutsideBufferIsRejected) {
  rt::Buffer b = ctx().buffer(100, rt::MemoryKind::Device, "b");
  EXPECT_THROW(b.view(96, 8), rt::Error);
  EXPECT_NO_THROW(b.view(96, 4));
}

TEST_F(VkTest, UploadSizeMismatchIsRejected) {
  rt::Buffer b = ctx().buffer(16, rt::MemoryKind::Device, "b");
  EXPECT_THROW(ctx().upload(b, std::vector<float>(3)), rt::Error);
}

}  // namespace
}  // namespace ptn::test
