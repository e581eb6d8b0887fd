// reduce_sum against its CPU reference on awkward sizes, and its determinism.
#include <cstring>

#include "nn/reduce_sum.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

TEST_F(VkTest, ReduceSumMatchesTheReferenceOnAwkwardSizes) {
  for (std::uint32_t n : {1u, 7u, 255u, 256u, 257u, 65537u, (1u << 20) + 3}) {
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

}  // namespace
}  // namespace ptn::test
