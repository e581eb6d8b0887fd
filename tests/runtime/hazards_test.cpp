// The barrier planner on its own: which command sequences need which barriers.
#include <gtest/gtest.h>

#include "runtime/hazards.h"

namespace ptn::rt {
namespace {

constexpr VkPipelineStageFlags kCompute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags kTransfer = VK_PIPELINE_STAGE_TRANSFER_BIT;

BufferUse use(std::uint64_t buffer, Access a, std::uint64_t begin = 0, std::uint64_t end = 64,
              VkPipelineStageFlags stage = kCompute) {
  return {buffer, begin, end, a, stage};
}

Barrier add(HazardTracker& t, std::initializer_list<BufferUse> uses) { return t.add(std::vector<BufferUse>(uses)); }

TEST(Hazards, ReadAfterWriteNeedsAMemoryBarrier) {
  HazardTracker t(kCompute);
  EXPECT_FALSE(add(t, {use(1, Access::Write)}).needed());
  const Barrier b = add(t, {use(1, Access::Read), use(2, Access::Write)});
  ASSERT_TRUE(b.needed());
  EXPECT_EQ(b.src_stages, kCompute);
  EXPECT_EQ(b.src_access, VkAccessFlags{VK_ACCESS_SHADER_WRITE_BIT});
  EXPECT_EQ(b.dst_access, VkAccessFlags{VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT});
}

TEST(Hazards, WriteAfterWriteNeedsAMemoryBarrier) {
  HazardTracker t(kCompute);
  add(t, {use(1, Access::Write)});
  const Barrier b = add(t, {use(1, Access::Write)});
  ASSERT_TRUE(b.needed());
  EXPECT_NE(b.src_access, 0u);
}

TEST(Hazards, WriteAfterReadNeedsOnlyAnExecutionBarrier) {
  HazardTracker t(kCompute);
  add(t, {use(1, Access::Read), use(2, Access::Write)});
  add(t, {use(3, Access::Write)});
  const Barrier b = add(t, {use(1, Access::Write)});
  ASSERT_TRUE(b.needed());
  // Buffer 2 and 3 were written before too: the barrier covers them as it clears the state.
  EXPECT_EQ(b.src_access, VkAccessFlags{VK_ACCESS_SHADER_WRITE_BIT});
}

TEST(Hazards, PureWriteAfterReadIsExecutionOnly) {
  HazardTracker t(kCompute);
  add(t, {use(1, Access::Read)});
  const Barrier b = add(t, {use(1, Access::Write)});
  ASSERT_TRUE(b.needed());
  EXPECT_EQ(b.src_access, 0u);
  EXPECT_EQ(b.dst_access, 0u);
}

TEST(Hazards, ReadsAndDisjointRangesNeedNoBarrier) {
  HazardTracker t(kCompute);
  add(t, {use(1, Access::Read)});
  EXPECT_FALSE(add(t, {use(1, Access::Read)}).needed());
  add(t, {use(2, Access::Write, 0, 64)});
  EXPECT_FALSE(add(t, {use(2, Access::Write, 64, 128)}).needed());
  EXPECT_TRUE(add(t, {use(2, Access::Read, 60, 70)}).needed());
}

TEST(Hazards, BarrierClearsEverythingBeforeIt) {
  HazardTracker t(kCompute);
  add(t, {use(1, Access::Write)});
  add(t, {use(2, Access::Write)});
  EXPECT_TRUE(add(t, {use(1, Access::Read)}).needed());
  // Buffer 2's write was before that barrier, so reading it needs none.
  EXPECT_FALSE(add(t, {use(2, Access::Read)}).needed());
  EXPECT_EQ(t.pending().size(), 2u);
}

TEST(Hazards, TransferToComputeUsesBothStages) {
  HazardTracker t(kCompute | kTransfer);
  add(t, {use(1, Access::Write, 0, 64, kTransfer)});
  const Barrier b = add(t, {use(1, Access::Read)});
  ASSERT_TRUE(b.needed());
  EXPECT_EQ(b.src_stages, kTransfer);
  EXPECT_EQ(b.src_access, VkAccessFlags{VK_ACCESS_TRANSFER_WRITE_BIT});
  EXPECT_EQ(b.dst_stages, kCompute | kTransfer);
  EXPECT_TRUE(b.dst_access & VK_ACCESS_SHADER_READ_BIT);
  EXPECT_TRUE(b.dst_access & VK_ACCESS_TRANSFER_READ_BIT);
}

}  // namespace
}  // namespace ptn::rt
