// bias_grad (nn/conv_gemm.h) against channel sums in double, and its two builds (rgba32f
// texels and 16 slots an invocation on CPU devices, storage loads) adding in the same order.
#include <cmath>
#include <cstring>
#include <limits>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  std::uint32_t batch, channels, positions;
};

// The decoder's three layers; rows no multiple of 4 (quads that wrap into the next row,
// three times for 3 positions); a last quad past the end; short (serial) sums.
std::vector<Case> cases() {
  return {{6, 256, 216}, {6, 96, 3375}, {6, 1, 32768}, {2, 3, 301}, {100, 2, 3}, {3, 2, 263}, {3, 5, 3}, {4, 3, 4}};
}

std::vector<float> device_bias_grad(rt::Context& ctx, const Case& c, const std::vector<float>& dy, bool accumulate) {
  nn::Tensor tdy(ctx, {c.batch, c.channels, c.positions}, "dy"), tdb(ctx, {c.channels}, "db");
  ctx.upload(tdy.buffer(), dy);
  ctx.upload(tdb.buffer(), std::vector<float>(c.channels, 0.5f));
  rt::Graph g(ctx);
  nn::bias_grad(g, c.batch, c.channels, c.positions, tdy.view().view, tdb.view().view, accumulate, "");
  g.run();
  return ctx.download<float>(tdb.buffer());
}

TEST_F(VkTest, BiasGradMatchesChannelSums) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(std::to_string(c.batch) + " x " + std::to_string(c.channels) + " x " + std::to_string(c.positions));
    const auto dy = random_floats(std::size_t{c.batch} * c.channels * c.positions, c.positions);
    const auto want = channel_sums(dy, c.channels, c.positions);
    EXPECT_LT(rel_l2(device_bias_grad(ctx(), c, dy, false), want), 1e-5);
    std::vector<double> plus_half = want;
    for (double& v : plus_half) v += 0.5;
    EXPECT_LT(rel_l2(device_bias_grad(ctx(), c, dy, true), plus_half), 1e-5);
  }
}

// Both builds read whole texels, a row's first and last shared with other channels' rows:
// a NaN or an Inf there must stay out of this channel's sum.
TEST_F(VkTest, BiasGradKeepsOtherChannelsOut) {
  const Case c{3, 3, 301};
  auto dy = random_floats(std::size_t{c.batch} * c.channels * c.positions, 7);
  for (std::uint32_t b = 0; b < c.batch; ++b)
    for (std::uint32_t s = 0; s < c.positions; ++s)
      dy[(b * c.channels + 1) * c.positions + s] =
          s % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  const auto want = channel_sums(dy, c.channels, c.positions);
  for (bool storage : {false, true}) {
    SCOPED_TRACE(storage ? "storage build" : "default build");
    if (storage) lower_limits("texel_buffer_elements=1");
    const auto got = device_bias_grad(ctx(), c, dy, false);
    EXPECT_TRUE(std::isnan(got[1]));
    for (std::uint32_t ch : {0u, 2u}) EXPECT_NEAR(got[ch], want[ch], 1e-4 * (1 + std::abs(want[ch])));
  }
}

TEST_F(VkTest, BiasGradBuildsGiveTheSameBits) {
  std::vector<std::vector<float>> dys, texel;
  for (const Case& c : cases()) {
    dys.push_back(random_floats(std::size_t{c.batch} * c.channels * c.positions, c.channels));
    texel.push_back(device_bias_grad(ctx(), c, dys.back(), false));
  }
  lower_limits("texel_buffer_elements=1");
  for (std::size_t i = 0; i < texel.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const auto storage = device_bias_grad(ctx(), cases()[i], dys[i], false);
    EXPECT_EQ(std::memcmp(texel[i].data(), storage.data(), storage.size() * sizeof(float)), 0);
  }
}

}  // namespace
}  // namespace ptn::test
