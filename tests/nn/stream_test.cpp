// The element-wise kernels of shaders/stream.glsl (fill, axpy, activations) in
// both builds: against their references at counts that are and are not multiples of 8,
// bit for bit the same in the CPU build (lavapipe's default) and in the storage build
// (the GPUs', forced here by a texel-buffer limit of 1), and the launches that split them.
#include <cstring>

#include "nn/activation.h"
#include "nn/axpy.h"
#include "nn/fill.h"
#include "nn/stream.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

// fill, axpy and tanh forward and backward over n floats; their results.
std::vector<std::vector<float>> run_all(rt::Context& c, std::uint32_t n) {
  nn::Tensor x(c, {n}, "x"), y(c, {n}, "y"), t(c, {n}, "t"), dt(c, {n}, "dt"), f(c, {n}, "f");
  c.upload(x.buffer(), random_floats(n, 1));
  c.upload(y.buffer(), random_floats(n, 2));
  c.upload(dt.buffer(), random_floats(n, 4));
  rt::Graph g(c);
  nn::fill(g, f.buffer(), n, 0.25f);
  nn::axpy(g, -1.5f, x.buffer(), y.buffer(), n);
  nn::activation_forward(g, nn::Activation::Tanh, x, t);
  nn::activation_backward(g, nn::Activation::Tanh, t, dt, dt);
  g.run();
  return {c.download<float>(f.buffer()), c.download<float>(y.buffer()), c.download<float>(t.buffer()),
          c.download<float>(dt.buffer())};
}

std::vector<std::vector<float>> reference(std::uint32_t n) {
  std::vector<float> f(n), y = random_floats(n, 2);
  const std::vector<float> x = random_floats(n, 1), d = random_floats(n, 4);
  nn::fill_reference(f, 0.25f);
  nn::axpy_reference(-1.5f, x, y);
  std::vector<double> t(n), dt(n);
  nn::activation_forward_reference(nn::Activation::Tanh, to_double(x), t);
  nn::activation_backward_reference(nn::Activation::Tanh, t, to_double(d), dt);
  return {f, y, std::vector<float>(t.begin(), t.end()), std::vector<float>(dt.begin(), dt.end())};
}

TEST_F(VkTest, StreamKernelsMatchTheirReferencesInBothBuilds) {
  rt::Context storage_only(lowered("texel_buffer_elements=1"));
  for (const std::uint32_t n : {1u, 7u, 8u, 1000u, 100003u}) {
    const auto cpu = run_all(ctx(), n), storage = run_all(storage_only, n), want = reference(n);
    for (std::size_t k = 0; k < want.size(); ++k) {
      SCOPED_TRACE("n " + std::to_string(n) + ", kernel " + std::to_string(k));
      EXPECT_EQ(std::memcmp(cpu[k].data(), storage[k].data(), n * sizeof(float)), 0) << "the builds differ";
      // float references are exact; tanh's reference is in double: within a few ulp
      for (std::uint32_t i = 0; i < n; ++i) ASSERT_NEAR(cpu[k][i], want[k][i], 4e-7f * (1 + std::abs(want[k][i]))) << i;
    }
  }
  expect_clean(storage_only);
}

// Under a workgroup count of 7 (the launches of 300001 floats then fit 7 workgroups each)
// every kernel stays right and the validation layer silent: a launch the graph split into
// several dispatches would bind the whole views in each, read and written without barriers.
TEST_F(VkTest, StreamLaunchesFitTheWorkgroupCount) {
  rt::Context few(lowered("workgroup_count=7"));
  const auto got = run_all(few, 300001), want = reference(300001);
  for (std::size_t k = 0; k < want.size(); ++k)
    for (std::uint32_t i = 0; i < 300001; i += 997)
      ASSERT_NEAR(got[k][i], want[k][i], 4e-7f * (1 + std::abs(want[k][i]))) << k;
  expect_clean(few);
}

// The CPU build takes the floats up to the last boundary aligned for both builds, in
// launches within the texel-buffer and storage ranges; the storage build the rest.
TEST_F(VkTest, StreamLaunchesSplitBodyAndTail) {
  rt::Context small(lowered("storage_buffer_range=64K"));
  nn::Tensor x(small, {50001}, "x");
  const auto launches = nn::stream_launches(small, {{rt::in(x.buffer())}}, 50001, 64);
  const bool cpu = small.info().type == "CPU" && small.info().shader_int64;
  std::uint64_t next = 0;
  for (const nn::StreamLaunch& l : launches) {
    EXPECT_EQ(l.first, next);
    EXPECT_LE(l.count * sizeof(float), 64u << 10);
    if (l.cpu) {
      EXPECT_EQ(l.count % 8, 0u);
    }
    next += l.count;
  }
  EXPECT_EQ(next, 50001u);
  EXPECT_EQ(launches.back().cpu, false);
  EXPECT_EQ(launches.front().cpu, cpu);
  // A view at an offset the CPU build cannot take goes to the storage build whole.
  const auto odd = nn::stream_launches(small, {{rt::in(x.buffer().view(16, 4000))}}, 1000, 64);
  EXPECT_EQ(odd.size(), 1u);
  EXPECT_FALSE(odd.front().cpu);
  // Under a texel-buffer limit of 1, the storage build takes everything.
  rt::Context storage_only(lowered("texel_buffer_elements=1"));
  nn::Tensor y(storage_only, {50001}, "y");
  for (const nn::StreamLaunch& l : nn::stream_launches(storage_only, {{rt::in(y.buffer())}}, 50001, 64))
    EXPECT_FALSE(l.cpu);
  expect_clean(small);
  expect_clean(storage_only);
}

}  // namespace
}  // namespace ptn::test
