// concat against the double-precision reference: forward and backward are copies, so
// exactly, and dx += dy one float addition, exactly the float of the double sum (the
// inputs, multiples of 2^-24 in [-1, 1), add exactly in double). Each gradient alone,
// accumulation of one and not the other, the float path (widths no multiple of 4) and the
// vec4 path, finite differences of the forward, a lowered workgroup count, shape errors.
#include "nn/concat.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  std::uint32_t batch, a, c;
};
// One column each; odd widths (the float path); one width of whole vec4s, one not; whole
// vec4s; pre-training's mixer input (identity 512 | rotated 512) and the benchmark's sizes.
const Case kCases[] = {{1, 1, 1}, {3, 5, 7}, {2, 8, 3}, {4, 8, 12}, {32, 512, 512}, {32, 1024, 512}};

class ConcatTest : public VkTest {
 protected:
  std::vector<float> forward(const Case& k, const std::vector<float>& x1, const std::vector<float>& x2) {
    nn::Tensor t1 = upload({k.batch, k.a}, x1, "x1"), t2 = upload({k.batch, k.c}, x2, "x2");
    nn::Tensor y(ctx(), {k.batch, k.a + k.c}, "y");
    rt::Graph g(ctx());
    nn::concat_forward(g, t1, t2, y);
    g.run();
    return ctx().download<float>(y.buffer());
  }

  // dx1 and dx2 for dy, each on top of its start value where accumulating (else the start is overwritten).
  void backward(const Case& k, const std::vector<float>& dy, std::vector<float>& dx1, std::vector<float>& dx2,
                bool acc1, bool acc2, bool want1 = true, bool want2 = true) {
    nn::Tensor t = upload({k.batch, k.a + k.c}, dy, "dy"), t1 = upload({k.batch, k.a}, dx1, "dx1"),
               t2 = upload({k.batch, k.c}, dx2, "dx2");
    rt::Graph g(ctx());
    nn::concat_backward(g, t, want1 ? t1.view() : nn::TensorView{}, want2 ? t2.view() : nn::TensorView{}, acc1, acc2);
    g.run();
    dx1 = ctx().download<float>(t1.buffer());
    dx2 = ctx().download<float>(t2.buffer());
  }
};

TEST_F(ConcatTest, ForwardMatchesTheReferenceExactly) {
  std::uint32_t seed = 1;
  for (const Case& k : kCases) {
    SCOPED_TRACE(std::to_string(k.batch) + " x (" + std::to_string(k.a) + " + " + std::to_string(k.c) + ")");
    const auto x1 = random_floats(k.batch * k.a, seed++), x2 = random_floats(k.batch * k.c, seed++);
    std::vector<double> want(k.batch * (k.a + k.c));
    nn::concat_forward_reference(to_double(x1), to_double(x2), k.batch, want);
    const auto got = forward(k, x1, x2);
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i], want[i]) << "y[" << i << "]";
  }
}

// Every combination of accumulating dx1 and dx2, and each gradient alone (the other's
// buffer then keeps its start values).
TEST_F(ConcatTest, BackwardMatchesTheReferenceExactly) {
  std::uint32_t seed = 100;
  for (const Case& k : kCases)
    for (int mode = 0; mode < 6; ++mode) {
      const bool acc1 = mode & 1, acc2 = mode & 2, want1 = mode != 4, want2 = mode != 5;
      SCOPED_TRACE(std::to_string(k.batch) + " x (" + std::to_string(k.a) + " + " + std::to_string(k.c) + "), mode " +
                   std::to_string(mode));
      const auto dy = random_floats(k.batch * (k.a + k.c), seed++);
      const auto start1 = random_floats(k.batch * k.a, seed++), start2 = random_floats(k.batch * k.c, seed++);
      std::vector<double> want1_v(start1.size()), want2_v(start2.size());
      nn::concat_backward_reference(to_double(dy), k.batch, want1_v, want2_v);
      std::vector<float> dx1 = start1, dx2 = start2;
      backward(k, dy, dx1, dx2, acc1, acc2, want1, want2);
      for (std::size_t i = 0; i < dx1.size(); ++i) {
        const double want = !want1 ? start1[i] : acc1 ? start1[i] + want1_v[i] : want1_v[i];
        ASSERT_EQ(dx1[i], static_cast<float>(want)) << "dx1[" << i << "]";
      }
      for (std::size_t i = 0; i < dx2.size(); ++i) {
        const double want = !want2 ? start2[i] : acc2 ? start2[i] + want2_v[i] : want2_v[i];
        ASSERT_EQ(dx2[i], static_cast<float>(want)) << "dx2[" << i << "]";
      }
    }
}

// Gradients as adjacent slices of one buffer, as a caller packing them would pass them.
TEST_F(ConcatTest, GradientsMaySliceOneBuffer) {
  const Case k{3, 4, 8};
  const auto dy = random_floats(36, 200);
  nn::Tensor t = upload({3, 12}, dy, "dy"), grads(ctx(), {36}, "grads");
  rt::Graph g(ctx());
  nn::concat_backward(g, t, {grads.buffer().view(0, 48), {3, 4}}, {grads.buffer().view(48, 96), {3, 8}});
  g.run();
  std::vector<double> dx1(12), dx2(24);
  nn::concat_backward_reference(to_double(dy), k.batch, dx1, dx2);
  dx1.insert(dx1.end(), dx2.begin(), dx2.end());
  EXPECT_EQ(to_double(ctx().download<float>(grads.buffer())), dx1);
}

// As in the unrolled rotator: two steps' backward in one graph, dx2 summing over both
// (the graph orders the second accumulation after the first), dx1 overwritten.
TEST_F(ConcatTest, AccumulatesOverStepsInOneGraph) {
  const auto dy1 = random_floats(3 * 12, 250), dy2 = random_floats(3 * 12, 251);
  nn::Tensor t1 = upload({3, 12}, dy1, "dy1"), t2 = upload({3, 12}, dy2, "dy2");
  nn::Tensor dx1(ctx(), {3, 4}, "dx1"), dx2 = upload({3, 8}, std::vector<float>(24, 0.0f), "dx2");
  rt::Graph g(ctx());
  nn::concat_backward(g, t1, dx1, dx2, false, true);
  nn::concat_backward(g, t2, dx1, dx2, false, true);
  g.run();
  std::vector<double> a1(12), a2(24), b1(12), b2(24);
  nn::concat_backward_reference(to_double(dy1), 3, a1, a2);
  nn::concat_backward_reference(to_double(dy2), 3, b1, b2);
  EXPECT_EQ(to_double(ctx().download<float>(dx1.buffer())), b1);
  const auto got = ctx().download<float>(dx2.buffer());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], static_cast<float>(a2[i] + b2[i])) << i;
}

// d/dx sum(r * y) of the double reference by central differences, step 0.25: the forward
// is linear, so only the rounding of the sums (below 1e-13) separates them.
TEST_F(ConcatTest, ReferenceBackwardMatchesFiniteDifferences) {
  const std::uint32_t batch = 3, a = 5, c = 7;
  std::vector<double> x1 = to_double(random_floats(batch * a, 300)), x2 = to_double(random_floats(batch * c, 301));
  const std::vector<double> r = to_double(random_floats(batch * (a + c), 302));
  std::vector<double> dx1(x1.size()), dx2(x2.size());
  nn::concat_backward_reference(r, batch, dx1, dx2);
  const auto loss = [&] {
    std::vector<double> y(r.size());
    nn::concat_forward_reference(x1, x2, batch, y);
    return dot(r, y);
  };
  for (std::size_t i = 0; i < x1.size(); ++i) ASSERT_NEAR(dx1[i], central_difference(loss, x1, i, 0.25), 1e-12) << i;
  for (std::size_t i = 0; i < x2.size(); ++i) ASSERT_NEAR(dx2[i], central_difference(loss, x2, i, 0.25), 1e-12) << i;
}

// The device's backward against central differences of sum(r * y) over the device's
// forward, for a sample of x1 and x2 (row ends and starts, the last), on both paths. y
// copies x exactly and the loss is summed in double: they agree within 1e-12.
TEST_F(ConcatTest, DeviceBackwardMatchesFiniteDifferencesOfTheDeviceForward) {
  for (const Case& k : {Case{3, 5, 7}, Case{4, 8, 12}}) {
    SCOPED_TRACE(std::to_string(k.a) + " + " + std::to_string(k.c));
    const auto x1 = random_floats(k.batch * k.a, 400), x2 = random_floats(k.batch * k.c, 401);
    const auto r = random_floats(k.batch * (k.a + k.c), 402);
    std::vector<float> dx1(x1.size()), dx2(x2.size());
    backward(k, r, dx1, dx2, false, false);
    const auto fd = [&](std::vector<float> p1, std::vector<float> p2, std::vector<float> m1, std::vector<float> m2,
                        double step) {
      return (dot(to_double(r), to_double(forward(k, p1, p2))) - dot(to_double(r), to_double(forward(k, m1, m2)))) /
             step;
    };
    for (std::size_t i : {std::size_t{0}, std::size_t{k.a - 1}, std::size_t{k.a}, x1.size() - 1}) {
      std::vector<float> p = x1, m = x1;
      p[i] += 0.25f;
      m[i] -= 0.25f;
      ASSERT_NEAR(dx1[i], fd(p, x2, m, x2, double(p[i]) - m[i]), 1e-12) << "x1[" << i << "]";
    }
    for (std::size_t i : {std::size_t{0}, std::size_t{k.c - 1}, std::size_t{k.c}, x2.size() - 1}) {
      std::vector<float> p = x2, m = x2;
      p[i] += 0.25f;
      m[i] -= 0.25f;
      ASSERT_NEAR(dx2[i], fd(x1, p, x1, m, double(p[i]) - m[i]), 1e-12) << "x2[" << i << "]";
    }
  }
}

// With 2 workgroups a dispatch, each invocation loops over many units.
TEST_F(ConcatTest, FewWorkgroupsLoopOverTheRest) {
  lower_limits("workgroup_count=2");
  for (const Case& k : {Case{3, 5, 7}, Case{32, 512, 512}}) {
    const auto x1 = random_floats(k.batch * k.a, 500), x2 = random_floats(k.batch * k.c, 501);
    std::vector<double> want(k.batch * (k.a + k.c)), dx1(x1.size()), dx2(x2.size());
    nn::concat_forward_reference(to_double(x1), to_double(x2), k.batch, want);
    const auto y = forward(k, x1, x2);
    EXPECT_EQ(to_double(y), want);
    std::vector<float> g1(x1.size()), g2(x2.size());
    backward(k, y, g1, g2, false, false);
    EXPECT_EQ(g1, x1);
    EXPECT_EQ(g2, x2);
  }
}

TEST_F(ConcatTest, WrongShapesAndOverlapsAreRejected) {
  nn::Tensor x1(ctx(), {2, 3}, "x1"), x2(ctx(), {2, 5}, "x2"), y(ctx(), {2, 8}, "y"), x3(ctx(), {3, 5}, "x3");
  nn::Tensor flat(ctx(), {16}, "flat"), big(ctx(), {64}, "big");
  rt::Graph g(ctx());
  const char* op = "concat_forward: ";
  EXPECT_EQ(error_of([&] { nn::concat_forward(g, x1, x3, y); }),
            std::string(op) + "x2 has shape [3, 5], expected [2, width] with width > 0");
  EXPECT_EQ(error_of([&] { nn::concat_forward(g, flat, x2, y); }),
            std::string(op) + "x1 has shape [16], expected [B, width] with B, width > 0");
  EXPECT_EQ(error_of([&] { nn::concat_forward(g, x1, x1, y); }),
            std::string(op) + "y has shape [2, 8], expected [2, 6]");
  const nn::TensorView short_view{x2.buffer().view(0, 16), {2, 5}};
  EXPECT_EQ(error_of([&] { nn::concat_forward(g, x1, short_view, y); }),
            std::string(op) + "x2 of shape [2, 5] needs 40 bytes, its view has 16");
  const nn::TensorView in{big.buffer().view(0, 24), {2, 3}}, out{big.buffer().view(16, 64), {2, 8}};
  EXPECT_EQ(error_of([&] { nn::concat_forward(g, in, x2, out); }), std::string(op) + "y and x1 overlap");
  op = "concat_backward: ";
  EXPECT_EQ(error_of([&] { nn::concat_backward(g, y, x1, x1); }),
            std::string(op) + "dy has shape [2, 8], expected [2, 6] (dx1's width + dx2's)");
  EXPECT_EQ(error_of([&] { nn::concat_backward(g, y, x3, x2); }),
            std::string(op) + "dx1 has shape [3, 5], expected [2, width] with width > 0");
  EXPECT_EQ(error_of([&] { nn::concat_backward(g, y, {}, y); }),
            std::string(op) + "dy has shape [2, 8], expected [2, D] with D > 8 (dx2's width, and the other's > 0)");
  EXPECT_EQ(error_of([&] { nn::concat_backward(g, out, in, x2); }), std::string(op) + "dx1 and dy overlap");
  const nn::TensorView g1{big.buffer().view(0, 24), {2, 3}}, g2{big.buffer().view(16, 40), {2, 5}};
  EXPECT_EQ(error_of([&] { nn::concat_backward(g, y, g1, g2); }), std::string(op) + "dx1 and dx2 overlap");
  EXPECT_EQ(g.node_count(), 0u);
}

}  // namespace
}  // namespace ptn::test
