// Standalone activations against the double-precision reference, finite-difference
// checks of both backwards (reference and device), determinism and shape errors.
#include <cmath>
#include <cstring>

#include "nn/activation.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

using nn::Activation;

const Activation kAll[] = {Activation::Relu, Activation::Sigmoid, Activation::Tanh};
// Batch 1 and more, sizes no multiple of the workgroup size, a decoder activation.
const std::vector<nn::Shape> kShapes = {{1, 1}, {1, 7}, {2, 3, 5, 7}, {3, 1000}, {6, 96, 5, 5, 5}};

// Inputs in [-6, 6) kept at least 0.05 from 0, so a central difference of step
// up to 1e-2 never straddles relu's kink.
std::vector<float> inputs(std::size_t n, std::uint32_t seed) {
  auto x = random_floats(n, seed, -6.0f, 6.0f);
  for (float& v : x)
    if (std::abs(v) < 0.05f) v = v < 0 ? -0.05f - v : 0.05f + v;
  return x;
}

class ActivationTest : public VkTest {
 protected:
  std::vector<float> forward(Activation f, const nn::Shape& shape, const std::vector<float>& x) {
    nn::Tensor xt = upload(shape, x, "x"), yt(ctx(), shape, "y");
    rt::Graph g(ctx());
    nn::activation_forward(g, f, xt, yt);
    g.run();
    return ctx().download<float>(yt.buffer());
  }

  std::vector<float> backward(Activation f, const nn::Shape& shape, const std::vector<float>& y,
                              const std::vector<float>& dy) {
    nn::Tensor yt = upload(shape, y, "y"), dyt = upload(shape, dy, "dy"), dxt(ctx(), shape, "dx");
    rt::Graph g(ctx());
    nn::activation_backward(g, f, yt, dyt, dxt);
    g.run();
    return ctx().download<float>(dxt.buffer());
  }
};

TEST_F(ActivationTest, ForwardMatchesTheReference) {
  for (Activation f : kAll)
    for (const nn::Shape& s : kShapes) {
      SCOPED_TRACE(std::string(nn::to_string(f)) + " " + nn::to_string(s));
      const auto x = inputs(nn::numel(s), 1);
      const auto got = forward(f, s, x);
      std::vector<double> want(x.size());
      nn::activation_forward_reference(f, to_double(x), want);
      // relu is exact; sigmoid and tanh from fp32 exp: within 4e-7 absolute (outputs lie in (-1, 1)).
      const double tol = f == Activation::Relu ? 0.0 : 4e-7;
      for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(got[i], want[i], tol) << "x = " << x[i];
    }
}

TEST_F(ActivationTest, BackwardMatchesTheReference) {
  for (Activation f : kAll)
    for (const nn::Shape& s : kShapes) {
      SCOPED_TRACE(std::string(nn::to_string(f)) + " " + nn::to_string(s));
      const auto y = forward(f, s, inputs(nn::numel(s), 2));
      const auto dy = random_floats(y.size(), 3);
      const auto got = backward(f, s, y, dy);
      std::vector<double> want(y.size());
      nn::activation_backward_reference(f, to_double(y), to_double(dy), want);
      // Two or three fp32 roundings of products of magnitude <= 1: within 3e-7 absolute.
      const double tol = f == Activation::Relu ? 0.0 : 3e-7;
      for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(got[i], want[i], tol) << "y = " << y[i];
    }
}

// d/dx sum(dy * f(x)) by central differences of the double reference, step 1e-6:
// truncation and rounding both below 1e-9.
TEST_F(ActivationTest, ReferenceBackwardMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (Activation f : kAll) {
    SCOPED_TRACE(nn::to_string(f));
    const auto x = to_double(inputs(500, 4)), dy = to_double(random_floats(500, 5));
    std::vector<double> y(x.size()), dx(x.size()), up(x.size()), down(x.size()), xs = x;
    nn::activation_forward_reference(f, x, y);
    nn::activation_backward_reference(f, y, dy, dx);
    for (std::size_t i = 0; i < x.size(); ++i) xs[i] = x[i] + h;
    nn::activation_forward_reference(f, xs, up);
    for (std::size_t i = 0; i < x.size(); ++i) xs[i] = x[i] - h;
    nn::activation_forward_reference(f, xs, down);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(dx[i], dy[i] * (up[i] - down[i]) / (2 * h), 1e-9) << x[i];
  }
}

// The device's backward against central differences of the device's own forward, in
// fp32 with step 1e-2: truncation (h^2/6 |f'''| <= 3.4e-5 for tanh) plus rounding
// (ulp(1) / h = 1.2e-5) stay below 1e-4 absolute, for |dy| <= 1.
TEST_F(ActivationTest, DeviceBackwardMatchesFiniteDifferencesOfTheDeviceForward) {
  const nn::Shape s{2, 3, 7, 11};
  const auto x = inputs(nn::numel(s), 6), dy = random_floats(nn::numel(s), 7);
  std::vector<float> xp(x.size()), xm(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + 1e-2f;
    xm[i] = x[i] - 1e-2f;
  }
  for (Activation f : kAll) {
    SCOPED_TRACE(nn::to_string(f));
    const auto dx = backward(f, s, forward(f, s, x), dy);
    const auto up = forward(f, s, xp), down = forward(f, s, xm);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double fd = (double(up[i]) - down[i]) / (double(xp[i]) - xm[i]);
      ASSERT_NEAR(dx[i], dy[i] * fd, 1e-4) << "x = " << x[i];
    }
  }
}

TEST_F(ActivationTest, ExtremeInputsSaturateWithoutNaN) {
  const std::vector<float> x = {-1e30f, -100.0f, -20.0f, 20.0f, 100.0f, 1e30f};
  const auto s = forward(Activation::Sigmoid, {6}, x), t = forward(Activation::Tanh, {6}, x);
  EXPECT_EQ(s, (std::vector<float>{0.0f, 0.0f, s[2], 1.0f, 1.0f, 1.0f}));
  EXPECT_NEAR(s[2], 2.06e-9, 1e-11);
  EXPECT_EQ(t, (std::vector<float>{-1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f}));
}

TEST_F(ActivationTest, InPlaceGivesTheSameResult) {
  const nn::Shape s{3, 1000};
  const auto x = inputs(3000, 8), dy = random_floats(3000, 9);
  for (Activation f : kAll) {
    nn::Tensor t = upload(s, x, "t"), y(ctx(), s, "y"), g = upload(s, dy, "g");
    rt::Graph graph(ctx());
    nn::activation_forward(graph, f, t, y);
    nn::activation_forward(graph, f, t, t);
    nn::activation_backward(graph, f, y, g, g);
    graph.run();
    EXPECT_EQ(ctx().download<float>(t.buffer()), forward(f, s, x)) << nn::to_string(f);
    EXPECT_EQ(ctx().download<float>(g.buffer()), backward(f, s, ctx().download<float>(y.buffer()), dy));
  }
}

TEST_F(ActivationTest, RepeatedRunsAreBitIdentical) {
  const nn::Shape s{6, 96, 5, 5, 5};
  const auto x = inputs(nn::numel(s), 10), dy = random_floats(nn::numel(s), 11);
  for (Activation f : kAll) {
    const auto y = forward(f, s, x);
    const auto dx = backward(f, s, y, dy);
    const auto y2 = forward(f, s, x), dx2 = backward(f, s, y, dy);
    EXPECT_EQ(std::memcmp(y.data(), y2.data(), y.size() * 4), 0) << nn::to_string(f);
    EXPECT_EQ(std::memcmp(dx.data(), dx2.data(), dx.size() * 4), 0) << nn::to_string(f);
  }
}

TEST_F(ActivationTest, WrongShapesAndOverlapsAreRejected) {
  nn::Tensor a(ctx(), {2, 8}, "a"), b(ctx(), {2, 8}, "b"), c(ctx(), {16}, "c"), big(ctx(), {64}, "big");
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::activation_forward(g, Activation::Relu, a, c); }),
            "activation_forward: y has shape [16], expected [2, 8]");
  EXPECT_EQ(error_of([&] { nn::activation_backward(g, Activation::Tanh, a, c, b); }),
            "activation_backward: dy has shape [16], expected [2, 8]");
  const nn::TensorView lo{big.buffer().view(0, 64), {16}}, hi{big.buffer().view(32, 64), {16}};
  EXPECT_EQ(error_of([&] { nn::activation_forward(g, Activation::Sigmoid, lo, hi); }),
            "activation_forward: x and y overlap without being the same view");
  EXPECT_EQ(error_of([&] { nn::activation_backward(g, Activation::Sigmoid, lo, c, hi); }),
            "activation_backward: dx overlaps y or dy without being the same view");
  const nn::TensorView short_view{a.buffer().view(0, 32), {2, 8}};
  EXPECT_EQ(error_of([&] { nn::activation_forward(g, Activation::Relu, short_view, b); }),
            "activation_forward: x of shape [2, 8] needs 64 bytes, its view has 32");
}

}  // namespace
}  // namespace ptn::test
