// Command graphs: barriers exactly where hazards are, results that are only
// right when they are, replays without re-recording, and per-node profiles.
#include <cstring>

#include "nn/axpy.h"
#include "nn/fill.h"
#include "nn/reduce_sum.h"
#include "runtime/error.h"
#include "runtime/graph.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

constexpr std::uint32_t kN = 10007;  // not a multiple of any workgroup size

class GraphTest : public VkTest {
 protected:
  rt::Buffer floats(std::uint32_t n, const char* name) {
    return ctx().buffer(n * sizeof(float), rt::MemoryKind::Device, name);
  }
};

// y = 0.5, then y += 2x ten times: every axpy reads what the previous one wrote.
TEST_F(GraphTest, DependentChainIsRightWithOneBarrierPerDependency) {
  const auto xs = random_floats(kN, 1);
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y");
  ctx().upload(x, xs);
  rt::Graph g(ctx());
  nn::fill(g, y, kN, 0.5f);
  for (int i = 0; i < 10; ++i) nn::axpy(g, 2.0f, x, y, kN);
  g.run();
  EXPECT_EQ(g.barrier_count(), 10u);
  std::vector<float> want(kN, 0.5f);
  for (int i = 0; i < 10; ++i) nn::axpy_reference(2.0f, xs, want);
  EXPECT_EQ(ctx().download<float>(y), want);  // same operations in the same order: bit-identical
}

TEST_F(GraphTest, IndependentLaunchesGetNoBarrier) {
  rt::Buffer a = floats(kN, "a"), b = floats(kN, "b"), c = floats(kN, "c");
  rt::Graph g(ctx());
  nn::fill(g, a, kN, 1.0f);
  nn::fill(g, b, kN, 2.0f);
  nn::fill(g, c, kN, 3.0f);
  g.run();
  EXPECT_EQ(g.barrier_count(), 0u);
  EXPECT_EQ(ctx().download<float>(b), std::vector<float>(kN, 2.0f));
}

TEST_F(GraphTest, DisjointViewsOfOneBufferAreIndependent) {
  rt::Buffer a = floats(2 * 1024, "a");
  rt::Graph g(ctx());
  nn::fill(g, a.view(0, 4096), 1024, 1.0f);
  nn::fill(g, a.view(4096, 4096), 1024, 2.0f);
  nn::fill(g, a.view(2048, 4096), 1024, 3.0f);  // overlaps both
  g.run();
  EXPECT_EQ(g.barrier_count(), 1u);
  const auto got = ctx().download<float>(a);
  EXPECT_EQ(got[0], 1.0f);
  EXPECT_EQ(got[511], 1.0f);
  EXPECT_EQ(got[512], 3.0f);
  EXPECT_EQ(got[1535], 3.0f);
  EXPECT_EQ(got[1536], 2.0f);
  EXPECT_EQ(got[2047], 2.0f);
}

// x is read by axpy and then overwritten: the write must wait for the read.
TEST_F(GraphTest, WriteAfterReadGetsABarrier) {
  const auto xs = random_floats(kN, 2);
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y");
  ctx().upload(x, xs);
  ctx().upload(y, std::vector<float>(kN, 1.0f));
  rt::Graph g(ctx());
  nn::axpy(g, 3.0f, x, y, kN);
  nn::fill(g, x, kN, -7.0f);
  g.run();
  EXPECT_EQ(g.barrier_count(), 1u);
  std::vector<float> want(kN, 1.0f);
  nn::axpy_reference(3.0f, xs, want);
  EXPECT_EQ(ctx().download<float>(y), want);
  EXPECT_EQ(ctx().download<float>(x), std::vector<float>(kN, -7.0f));
}

// Transfer and compute nodes in one graph: fill by transfer, copy, then a kernel.
TEST_F(GraphTest, TransferAndComputeNodesOrderCorrectly) {
  const auto xs = random_floats(kN, 3);
  rt::Buffer staging = ctx().buffer(kN * sizeof(float), rt::MemoryKind::Upload, "staging");
  std::memcpy(staging.mapped(), xs.data(), kN * sizeof(float));
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y");
  rt::Buffer result = ctx().buffer(kN * sizeof(float), rt::MemoryKind::Readback, "result");
  rt::Graph g(ctx());
  g.copy(staging, x, "upload x");
  float one = 1.0f;
  std::uint32_t one_bits;
  std::memcpy(&one_bits, &one, 4);
  g.fill(y, one_bits, "y = 1");
  nn::axpy(g, -1.0f, x, y, kN);
  g.copy(y, result, "read back y");
  g.run();
  EXPECT_EQ(g.barrier_count(), 2u);  // before axpy (both transfers), before the read-back copy
  std::vector<float> want(kN, 1.0f);
  nn::axpy_reference(-1.0f, xs, want);
  std::vector<float> got(kN);
  std::memcpy(got.data(), result.mapped(), kN * sizeof(float));
  EXPECT_EQ(got, want);
}

// Rows laid out anew: 3 rows of 5 floats, 7 apart, into rows 9 apart; the gaps keep
// what was there. Views that the rows overrun, or that overlap, are refused.
TEST_F(GraphTest, CopyRowsMovesRowsBetweenStrides) {
  std::vector<float> src(3 * 7), before(3 * 9, -1.0f);
  for (std::size_t i = 0; i < src.size(); ++i) src[i] = float(i);
  rt::Buffer a = floats(3 * 7, "a"), b = floats(3 * 9, "b");
  ctx().upload(a, src);
  ctx().upload(b, before);
  rt::Graph g(ctx());
  g.copy_rows(a, 7 * sizeof(float), b, 9 * sizeof(float), 3, 5 * sizeof(float));
  g.run();
  std::vector<float> want = before;
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 5; ++i) want[r * 9 + i] = src[r * 7 + i];
  EXPECT_EQ(ctx().download<float>(b), want);
  rt::Graph bad(ctx());
  EXPECT_THROW(bad.copy_rows(a, 7 * sizeof(float), b, 12 * sizeof(float), 3, 5 * sizeof(float)), rt::Error);
  EXPECT_THROW(bad.copy_rows(a, 7 * sizeof(float), b, 4 * sizeof(float), 3, 5 * sizeof(float)), rt::Error);
  EXPECT_THROW(bad.copy_rows(a.view(0, 40), 20, a.view(20, 40), 20, 2, 20), rt::Error);
  EXPECT_THROW(bad.copy_rows(a, 4, b, 4, 0, 4), rt::Error);
}

// Without barriers a read-after-write is a hazard, and synchronization validation
// says so: this is what lets the other tests fail on lavapipe, which runs
// dispatches one after another whatever the barriers. (Validation layer 1.3.239
// reports no write-after-write between two dispatches; hazards_test covers those.)
TEST_F(GraphTest, MissingBarriersAreReportedBySyncValidation) {
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y");
  ctx().upload(x, std::vector<float>(kN, 1.0f));
  rt::Graph g(ctx(), rt::GraphOptions{.profile = true, .barriers = false});
  nn::fill(g, y, kN, 0.5f);
  nn::axpy(g, 2.0f, y, x, kN);
  g.run();
  EXPECT_EQ(g.barrier_count(), 1u);  // planned, but left out
  const auto messages = ctx().instance().take_validation_messages();
  ASSERT_FALSE(messages.empty());
  EXPECT_NE(messages.front().find("SYNC-HAZARD-READ-AFTER-WRITE"), std::string::npos) << messages.front();
}

TEST_F(GraphTest, ReplayedHundredTimesGivesBitIdenticalResults) {
  const auto xs = random_floats(kN, 4);
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y"), sum = floats(1, "sum");
  rt::Buffer scratch = ctx().buffer(nn::reduce_sum_scratch_bytes(ctx(), kN), rt::MemoryKind::Device, "scratch");
  ctx().upload(x, xs);
  rt::Graph g(ctx());
  nn::fill(g, y, kN, 0.25f);
  nn::axpy(g, 1.5f, x, y, kN);
  nn::reduce_sum(g, y, kN, scratch, sum);
  g.record();
  std::uint32_t first = 0;
  for (int r = 0; r < 100; ++r) {
    g.run();
    const float s = ctx().download<float>(sum)[0];
    std::uint32_t bits;
    std::memcpy(&bits, &s, 4);
    if (r == 0) first = bits;
    ASSERT_EQ(bits, first) << "replay " << r;
  }
  std::vector<float> ys(kN, 0.25f);
  nn::axpy_reference(1.5f, xs, ys);
  float first_f;
  std::memcpy(&first_f, &first, 4);
  EXPECT_NEAR(first_f, nn::reduce_sum_reference(ys), 1e-3);
}

TEST_F(GraphTest, SubmitWithoutWaitThenSubmitAgainWaitsForThePrevious) {
  rt::Buffer x = floats(kN, "x"), y = floats(kN, "y");
  ctx().upload(x, std::vector<float>(kN, 1.0f));
  ctx().upload(y, std::vector<float>(kN, 0.0f));
  rt::Graph g(ctx());
  nn::axpy(g, 1.0f, x, y, kN);
  for (int i = 0; i < 5; ++i) g.submit();
  g.wait();
  EXPECT_EQ(ctx().download<float>(y), std::vector<float>(kN, 5.0f));
}

TEST_F(GraphTest, ProfileTimesEveryNode) {
  rt::Buffer x = floats(1 << 20, "x"), y = floats(1 << 20, "y");
  rt::Graph g(ctx());
  nn::fill(g, x, 1 << 20, 1.0f);
  nn::axpy(g, 1.0f, x, y, 1 << 20);
  g.run();
  ASSERT_EQ(g.profile().size(), 2u);
  EXPECT_EQ(g.profile()[0].name, "fill");
  EXPECT_EQ(g.profile()[1].name, "axpy");
  for (const auto& p : g.profile()) EXPECT_GT(p.ms, 0.0) << p.name;
  EXPECT_GT(g.profile()[1].gflops(), 0.0);
  EXPECT_NE(g.profile_report().find("GB/s"), std::string::npos);
}

TEST_F(GraphTest, RecordedGraphTakesNoMoreNodes) {
  rt::Buffer y = floats(16, "y");
  rt::Graph g(ctx());
  nn::fill(g, y, 16, 1.0f);
  g.record();
  EXPECT_THROW(nn::fill(g, y, 16, 2.0f), rt::Error);
}

}  // namespace
}  // namespace ptn::test
