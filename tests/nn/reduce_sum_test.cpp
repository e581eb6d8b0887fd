// reduce_sum against its CPU reference on awkward sizes, its determinism, and its two
// builds (texel loads on CPU devices, storage loads) adding in the same order.
#include <cstring>

#include "nn/reduce_sum.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

TEST_F(VkTest, ReduceSumMatchesTheReferenceOnAwkwardSizes) {
  for (std::uint32_t n : {1u, 7u, 255u, 256u, 257u, 16384u, 16388u, 65537u, 1u << 20, (1u << 20) + 3}) {
    const auto xs = random_floats(n, n, 0.0f, 1.0f);  // positive: relative error is meaningful
    const double want = nn::reduce_sum_reference(xs);
    // fp32 tree sums: error grows like log2(n) ulps.
    EXPECT_NEAR(device_sum(ctx(), xs), want, 1e-6 * want * std::log2(2.0 * n)) << "n = " << n;
  }
}

TEST_F(VkTest, ReduceSumIsBitIdenticalAcrossGraphs) {
  const auto xs = random_floats(123457, 9);
  const float a = device_sum(ctx(), xs), b = device_sum(ctx(), xs);
  EXPECT_EQ(std::memcmp(&a, &b, 4), 0);
}

// Many workgroups (the last one adds the others' sums) in the CPU build, then in the
// storage build, forced by a texel-buffer limit.
TEST_F(VkTest, ReduceSumBuildsGiveTheSameBits) {
  const auto xs = random_floats(1u << 20, 11);
  const float texel = device_sum(ctx(), xs);
  lower_limits("texel_buffer_elements=1");
  const float storage = device_sum(ctx(), xs);
  EXPECT_EQ(std::memcmp(&texel, &storage, 4), 0) << texel << " against " << storage;
}

}  // namespace
}  // namespace ptn::test
