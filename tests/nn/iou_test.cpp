// IoU against the reference: exact counts, the ratio within Vulkan's division
// precision, the empty-union rule, the threshold, determinism, many instances, errors.
#include <cmath>
#include <cstring>

#include "nn/iou.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Result {
  std::vector<float> iou;
  std::vector<std::uint32_t> counts;
};

Result device_iou(rt::Context& c, const nn::Shape& s, const std::vector<float>& pred, const std::vector<float>& truth,
                  float threshold = 0.5f) {
  nn::Tensor p(c, s, "pred"), t(c, s, "truth"), out(c, {s[0]}, "iou");
  rt::Buffer counts = c.buffer(8ull * s[0], rt::MemoryKind::Device, "counts");
  c.upload(p.buffer(), pred);
  c.upload(t.buffer(), truth);
  rt::Graph g(c);
  nn::iou(g, p, t, out, counts, threshold);
  g.run();
  return {c.download<float>(out.buffer()), c.download<std::uint32_t>(counts)};
}

// Occupancy like a decoder's output: probabilities, and a 0/1 truth correlated with them.
void volumes(std::size_t n, std::uint32_t seed, std::vector<float>& pred, std::vector<float>& truth) {
  pred = random_floats(n, seed, 0.0f, 1.0f);
  const auto noise = random_floats(n, seed + 1, -0.3f, 0.3f);
  truth.resize(n);
  for (std::size_t i = 0; i < n; ++i) truth[i] = pred[i] + noise[i] > 0.6f ? 1.0f : 0.0f;
}

TEST_F(VkTest, IouMatchesTheReference) {
  for (const nn::Shape& s : std::vector<nn::Shape>{{1, 1, 1, 1}, {1, 5, 7, 9}, {3, 32, 32, 32}, {6, 33, 17, 5}}) {
    SCOPED_TRACE(nn::to_string(s));
    std::vector<float> pred, truth;
    volumes(nn::numel(s), 1, pred, truth);
    const Result got = device_iou(ctx(), s, pred, truth);
    std::vector<double> want(s[0]);
    std::vector<std::uint32_t> counts(2 * s[0]);
    nn::iou_reference(pred, truth, s[0], 0.5f, want, counts);
    EXPECT_EQ(got.counts, counts);  // integer counts: exact
    // I / U in fp32: Vulkan allows 2.5 ulp for a division, so within 3 ulp of the exact ratio.
    for (std::uint32_t n = 0; n < s[0]; ++n) EXPECT_NEAR(got.iou[n], want[n], 3 * 6e-8 * want[n]) << n;
  }
}

// The CPU build (sizes a multiple of 4) and the storage build, forced by a texel-buffer
// limit, count the same.
TEST_F(VkTest, IouBuildsCountTheSame) {
  const nn::Shape s{6, 32, 32, 32};
  std::vector<float> pred, truth;
  volumes(nn::numel(s), 3, pred, truth);
  const Result texel = device_iou(ctx(), s, pred, truth);
  lower_limits("texel_buffer_elements=1");
  const Result storage = device_iou(ctx(), s, pred, truth);
  EXPECT_EQ(texel.counts, storage.counts);
  EXPECT_EQ(texel.iou, storage.iou);
}

TEST_F(VkTest, IouOfEmptyUnionIsOneAndDisjointIsZero) {
  const nn::Shape s{3, 2, 2, 2};
  std::vector<float> pred(24, 0.0f), truth(24, 0.0f);
  for (int i = 8; i < 16; ++i) pred[i] = 0.9f;              // instance 1: predicted only
  for (int i = 16; i < 24; ++i) pred[i] = truth[i] = 1.0f;  // instance 2: identical
  const Result r = device_iou(ctx(), s, pred, truth);
  EXPECT_EQ(r.iou, (std::vector<float>{1.0f, 0.0f, 1.0f}));
  EXPECT_EQ(r.counts, (std::vector<std::uint32_t>{0, 0, 0, 8, 8, 8}));
}

// A prediction exactly at the threshold is not occupied.
TEST_F(VkTest, IouThresholdIsStrict) {
  const nn::Shape s{1, 4};
  const std::vector<float> pred{0.5f, 0.31f, 0.3f, 0.8f}, truth{1.0f, 1.0f, 1.0f, 0.0f};
  EXPECT_EQ(device_iou(ctx(), s, pred, truth).counts, (std::vector<std::uint32_t>{0, 4}));
  const Result r = device_iou(ctx(), s, pred, truth, 0.3f);
  EXPECT_EQ(r.counts, (std::vector<std::uint32_t>{2, 4}));
  EXPECT_EQ(r.iou[0], 0.5f);
}

TEST_F(VkTest, IouIsBitIdenticalAcrossRuns) {
  const nn::Shape s{6, 32, 32, 32};
  std::vector<float> pred, truth;
  volumes(nn::numel(s), 2, pred, truth);
  const Result a = device_iou(ctx(), s, pred, truth), b = device_iou(ctx(), s, pred, truth);
  EXPECT_EQ(std::memcmp(a.iou.data(), b.iou.data(), a.iou.size() * 4), 0);
  EXPECT_EQ(a.counts, b.counts);
}

// More instances than workgroups per dispatch: the runtime splits the launch.
TEST(Iou, ManyInstancesUnderALoweredWorkgroupCount) {
  rt::Context c(lowered("workgroup_count=3"));
  const nn::Shape s{10, 7, 7};
  std::vector<float> pred, truth;
  volumes(nn::numel(s), 3, pred, truth);
  std::vector<double> want(10);
  std::vector<std::uint32_t> counts(20);
  nn::iou_reference(pred, truth, 10, 0.5f, want, counts);
  EXPECT_EQ(device_iou(c, s, pred, truth).counts, counts);
  EXPECT_TRUE(c.instance().take_validation_messages().empty());
}

TEST_F(VkTest, IouRejectsWrongShapes) {
  nn::Tensor p(ctx(), {2, 4, 4}, "pred"), t(ctx(), {2, 16}, "truth"), out(ctx(), {2}, "iou"), out3(ctx(), {3}, "iou");
  rt::Buffer counts = ctx().buffer(16, rt::MemoryKind::Device, "counts");
  rt::Buffer few = ctx().buffer(8, rt::MemoryKind::Device, "few");
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::iou(g, p, t, out, counts); }), "iou: truth has shape [2, 16], expected [2, 4, 4]");
  EXPECT_EQ(error_of([&] { nn::iou(g, p, p, out3, counts); }), "iou: out has shape [3], expected [2]");
  EXPECT_EQ(error_of([&] { nn::iou(g, p, p, out, few); }),
            "iou: counts holds 2 uints, 4 needed (intersection and union per instance)");
  EXPECT_NO_THROW(nn::iou(g, p, p, out, counts));
}

}  // namespace
}  // namespace ptn::test
