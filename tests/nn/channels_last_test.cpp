// channels_last against its CPU reference, in both builds (x as r32f texels on CPU
// devices, storage loads), u64vec4, vec4 and float stores, and its errors.
#include "nn/channels_last.h"
#include "nn/tensor.h"
#include "runtime/error.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  std::uint32_t batch, channels, positions;
};

// deconv1's and deconv3's x (the paper's decoder), channels a multiple of 4 but not of 8
// (vec4 stores) and of neither (float stores), one position, one channel.
std::vector<Case> cases() { return {{6, 512, 27}, {6, 96, 3375}, {2, 12, 5}, {2, 5, 7}, {3, 8, 1}, {2, 1, 9}}; }

std::vector<float> device_channels_last(rt::Context& ctx, const Case& c, const std::vector<float>& x) {
  nn::Tensor tx(ctx, {c.batch, c.channels, c.positions}, "x"), ty(ctx, {c.batch, c.positions, c.channels}, "y");
  ctx.upload(tx.buffer(), x);
  rt::Graph g(ctx);
  nn::channels_last(g, c.batch, c.channels, c.positions, tx.view().view, ty.view().view);
  g.run();
  return ctx.download<float>(ty.buffer());
}

class ChannelsLastTest : public VkTest {
 protected:
  void check_cases() {
    for (const Case& c : cases()) {
      SCOPED_TRACE(std::to_string(c.batch) + " x " + std::to_string(c.channels) + " x " + std::to_string(c.positions));
      const auto x = random_floats(std::size_t{c.batch} * c.channels * c.positions, c.positions);
      const auto want = nn::channels_last_reference(to_double(x), c.batch, c.channels, c.positions);
      const auto got = device_channels_last(ctx(), c, x);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(double(got[i]), want[i]) << "element " << i;
    }
  }
};

TEST_F(ChannelsLastTest, MatchesReference) { check_cases(); }

TEST_F(ChannelsLastTest, MatchesReferenceFromStorageBuffers) {
  lower_limits("texel_buffer_elements=1");
  check_cases();
}

TEST_F(ChannelsLastTest, RejectsShortAndOverlappingViews) {
  nn::Tensor x(ctx(), {2, 4, 3}, "x"), y(ctx(), {2, 4, 3}, "y");
  rt::Graph g(ctx());
  EXPECT_THROW(nn::channels_last(g, 2, 4, 4, x.view().view, y.view().view), rt::Error);
  EXPECT_THROW(nn::channels_last(g, 2, 4, 3, x.view().view, x.view().view), rt::Error);
  EXPECT_THROW(nn::channels_last(g, 0, 4, 3, x.view().view, y.view().view), rt::Error);
}

}  // namespace
}  // namespace ptn::test
