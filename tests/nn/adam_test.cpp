// Adam against the double-precision reference over several steps (L2 and decoupled
// weight decay), determinism, hyperparameters changed between replays of one recorded
// graph, updates split under a small storage buffer range, and errors.
#include <cmath>
#include <cstring>
#include <sstream>

#include "nn/adam.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

using nn::WeightDecay;

struct Adam {
  nn::Tensor param, grad, m, v;
  rt::Buffer hyper, nonfinite;
};

class AdamTest : public VkTest {
 protected:
  Adam make(rt::Context& c, const nn::Shape& s, const std::vector<float>& p0) {
    Adam a{{c, s, "param"},
           {c, s, "grad"},
           {c, s, "m"},
           {c, s, "v"},
           c.buffer(nn::kAdamHyperBytes, rt::MemoryKind::Device, "hyper"),
           c.buffer(sizeof(std::uint32_t), rt::MemoryKind::Device, "nonfinite")};
    c.upload(a.nonfinite, std::vector<std::uint32_t>{0});
    c.upload(a.param.buffer(), p0);
    c.upload(a.m.buffer(), std::vector<float>(p0.size(), 0.0f));
    c.upload(a.v.buffer(), std::vector<float>(p0.size(), 0.0f));
    return a;
  }

  // `steps` steps on one recorded graph, a new gradient uploaded before each; returns param.
  std::vector<float> run(rt::Context& c, const nn::Shape& s, const nn::AdamConfig& config, WeightDecay decay, int steps,
                         std::size_t* launches = nullptr) {
    const std::size_t n = nn::numel(s);
    Adam a = make(c, s, random_floats(n, 1));
    rt::Graph g(c);
    nn::adam(g, a.param, a.grad, a.m, a.v, a.hyper, a.nonfinite, decay);
    if (launches) *launches = g.node_count();
    for (int t = 1; t <= steps; ++t) {
      c.upload(a.grad.buffer(), random_floats(n, 100 + t));
      nn::adam_write_step(c, a.hyper, config, t);
      g.run();
    }
    return c.download<float>(a.param.buffer());
  }

  static std::vector<double> reference(const nn::Shape& s, const nn::AdamConfig& config, WeightDecay decay, int steps) {
    const std::size_t n = nn::numel(s);
    auto p = to_double(random_floats(n, 1));
    std::vector<double> m(n, 0.0), v(n, 0.0);
    for (int t = 1; t <= steps; ++t)
      nn::adam_reference(config, decay, t, to_double(random_floats(n, 100 + t)), p, m, v);
    return p;
  }
};

// lr 1e-2 and weight decay 0.1 so that every term moves the parameters visibly.
const nn::AdamConfig kConfig{.lr = 1e-2f, .weight_decay = 0.1f};

TEST_F(AdamTest, MatchesTheReferenceOverSeveralSteps) {
  const int steps = 10;
  for (WeightDecay decay : {WeightDecay::L2, WeightDecay::Decoupled})
    for (const nn::Shape& s : std::vector<nn::Shape>{{1}, {3, 5}, {64}, {10007}}) {
      SCOPED_TRACE(nn::to_string(s) + (decay == WeightDecay::L2 ? " L2" : " decoupled"));
      const auto got = run(ctx(), s, kConfig, decay, steps);
      const auto want = reference(s, kConfig, decay, steps);
      // Each step rounds p once, twice with decoupled decay (|p| < 2: 6e-8 each), plus lr
      // times a ratio of magnitude about 1 (1e-2 * 4e-7): about 1e-7 a step, 1e-6 over 10.
      for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got[i], want[i], 1e-6) << i;
    }
}

TEST_F(AdamTest, PtnDefaultsMatchTheReference) {
  const nn::Shape s{4099};
  const auto got = run(ctx(), s, {}, WeightDecay::L2, 5);
  const auto want = reference(s, {}, WeightDecay::L2, 5);
  // lr 1e-4: the rounding of p (6e-8 a step) dominates: within 4e-7 over 5 steps.
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got[i], want[i], 4e-7) << i;
}

TEST_F(AdamTest, RepeatedRunsAreBitIdentical) {
  const nn::Shape s{10007};
  for (WeightDecay decay : {WeightDecay::L2, WeightDecay::Decoupled}) {
    const auto a = run(ctx(), s, kConfig, decay, 3), b = run(ctx(), s, kConfig, decay, 3);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * 4), 0);
  }
}

// One recorded graph; lr changed in the buffer between its replays.
TEST_F(AdamTest, ChangingTheLearningRateBetweenReplaysTakesEffect) {
  const nn::Shape s{1000};
  const std::size_t n = 1000;
  const auto p0 = random_floats(n, 1), g1 = random_floats(n, 2), g2 = random_floats(n, 3), g3 = random_floats(n, 4);
  Adam a = make(ctx(), s, p0);
  rt::Graph g(ctx());
  nn::adam(g, a.param, a.grad, a.m, a.v, a.hyper, a.nonfinite, WeightDecay::Decoupled);
  g.record();
  nn::AdamConfig c = kConfig;
  auto p = to_double(p0);
  std::vector<double> m(n, 0.0), v(n, 0.0);
  const std::vector<float> lrs{1e-2f, 0.0f, 5e-2f};
  const std::vector<float>* grads[] = {&g1, &g2, &g3};
  for (std::uint32_t t = 1; t <= 3; ++t) {
    c.lr = lrs[t - 1];
    const auto before = ctx().download<float>(a.param.buffer());
    ctx().upload(a.grad.buffer(), *grads[t - 1]);
    nn::adam_write_step(ctx(), a.hyper, c, t);
    g.run();
    nn::adam_reference(c, WeightDecay::Decoupled, t, to_double(*grads[t - 1]), p, m, v);
    const auto got = ctx().download<float>(a.param.buffer());
    if (c.lr == 0) {
      EXPECT_EQ(got, before) << "lr 0 must leave the parameters as they are";
    }
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(got[i], p[i], 1e-6) << "step " << t << ", " << i;  // as above
  }
}

TEST_F(AdamTest, WriteStepStoresTheStepAndItsBiasCorrections) {
  rt::Buffer hyper = ctx().buffer(nn::kAdamHyperBytes, rt::MemoryKind::Device, "hyper");
  nn::adam_write_step(ctx(), hyper, {}, 3);
  shader::AdamHyper h;
  ctx().download(hyper, &h);
  EXPECT_EQ(h.step, 3u);
  EXPECT_EQ(h.lr, 1e-4f);
  EXPECT_EQ(h.weight_decay, 1e-3f);
  const double b1 = 0.9f, b2 = 0.999f;
  EXPECT_FLOAT_EQ(h.step_size, float(1e-4f * std::sqrt(1 - b2 * b2 * b2) / (1 - b1 * b1 * b1)));
}

// 50001 floats (195 KiB) under a 64 KiB storage buffer range: on lavapipe four launches
// of the CPU build (the last of 848 floats) and one of the storage build for the last
// float; under a texel limit of 1, four of the storage build, the last ending in a partial
// vec4. Both give the same bits as one launch.
TEST_F(AdamTest, LargeTensorsAreUpdatedInSeveralLaunches) {
  for (const auto& [limits, expected] :
       {std::pair{"storage_buffer_range=64K", 5u}, std::pair{"storage_buffer_range=64K,texel_buffer_elements=1", 4u}}) {
    rt::Context small(lowered(limits));
    std::size_t launches = 0;
    const nn::Shape s{50001};
    const auto got = run(small, s, kConfig, WeightDecay::L2, 3, &launches);
    EXPECT_EQ(launches, expected) << limits;
    EXPECT_EQ(got, run(ctx(), s, kConfig, WeightDecay::L2, 3)) << limits;
    expect_clean(small);
  }
}

// The flag is set where a new parameter is NaN or Inf (from a NaN or Inf gradient), in
// the CPU build and in the storage build (the tail of 10007 floats, and under a texel
// limit of 1), and left alone otherwise.
TEST_F(AdamTest, NonFiniteParametersSetTheFlag) {
  for (const char* limits : {"", "texel_buffer_elements=1"}) {
    rt::Context c(lowered(limits));
    for (const std::size_t at : {std::size_t{0}, std::size_t{5000}, std::size_t{10006}})
      for (const float bad : {0.0f, NAN, INFINITY}) {
        const std::size_t n = 10007;
        Adam a = make(c, {static_cast<std::uint32_t>(n)}, random_floats(n, 1));
        std::vector<float> grad = random_floats(n, 2);
        grad[at] = bad == 0.0f ? grad[at] : bad;
        c.upload(a.grad.buffer(), grad);
        nn::adam_write_step(c, a.hyper, kConfig, 1);
        rt::Graph g(c);
        nn::adam(g, a.param, a.grad, a.m, a.v, a.hyper, a.nonfinite);
        g.run();
        const std::uint32_t want = bad == 0.0f ? 0u : 1u;
        EXPECT_EQ(c.download<std::uint32_t>(a.nonfinite)[0], want) << limits << " at " << at << " " << bad;
      }
    expect_clean(c);
  }
}

TEST_F(AdamTest, WrongArgumentsAreRejected) {
  nn::Tensor p(ctx(), {10}, "p"), g(ctx(), {10}, "g"), m(ctx(), {10}, "m"), v(ctx(), {2, 5}, "v");
  rt::Buffer hyper = ctx().buffer(nn::kAdamHyperBytes, rt::MemoryKind::Device, "hyper");
  rt::Buffer tiny = ctx().buffer(16, rt::MemoryKind::Device, "tiny");
  rt::Graph graph(ctx());
  EXPECT_EQ(error_of([&] { nn::adam(graph, p, g, m, v, hyper, tiny); }), "adam: v has shape [2, 5], expected [10]");
  // One ostringstream, not operator+ on strings: g++ 12 -O3 warns falsely (-Warray-bounds) there.
  std::ostringstream want;
  want << "adam: the hyperparameter buffer holds 16 bytes, " << nn::kAdamHyperBytes << " needed";
  EXPECT_EQ(error_of([&] { nn::adam(graph, p, g, m, m, tiny, tiny); }), want.str());
  EXPECT_EQ(error_of([&] { nn::adam_write_step(ctx(), hyper, {}, 0); }), "adam: steps are counted from 1");
  EXPECT_EQ(error_of([&] { nn::adam_write_step(ctx(), hyper, {.beta2 = 1.0f}, 1); }),
            "adam: betas must lie in [0, 1), got 0.900000 and 1.000000");
}

}  // namespace
}  // namespace ptn::test
