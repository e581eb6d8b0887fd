// bilinear forward and backward against the double-precision reference, for both GEMM
// variants, at odd sizes and the rotator's (B 32 and 2, I = O = 512, J = 3); accumulate and
// optional gradients; finite differences of the reference and of the device gradients
// (one layer, and two unrolled rotator steps sharing their weights); shape errors.
#include <algorithm>

#include "nn/activation.h"
#include "nn/bilinear.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

using nn::Activation;

struct Case {
  std::uint32_t batch, in1, in2, out;  // B, I, J, O
  Activation activation;
  nn::Shape x1() const { return {batch, in1}; }
  nn::Shape x2() const { return {batch, in2}; }
  nn::Shape w() const { return {out, in1, in2}; }
  nn::Shape y() const { return {batch, out}; }
};

std::string name(const Case& c) {
  return "B " + std::to_string(c.batch) + " I " + std::to_string(c.in1) + " J " + std::to_string(c.in2) + " O " +
         std::to_string(c.out) + " " + nn::to_string(c.activation);
}

// Host values of a case's inputs, weights in [-0.05, 0.05) as an initialised layer's.
struct Inputs {
  std::vector<float> x1, x2, w, b, dy;
  explicit Inputs(const Case& c, std::uint32_t seed = 1)
      : x1(random_floats(nn::numel(c.x1()), seed)),
        x2(random_floats(nn::numel(c.x2()), seed + 1)),
        w(random_floats(nn::numel(c.w()), seed + 2, -0.05f, 0.05f)),
        b(random_floats(c.out, seed + 3)),
        dy(random_floats(nn::numel(c.y()), seed + 4)) {}
};

// The reference's pre-activations of a case, for keeping finite differences off relu's kink.
double smallest_magnitude(const std::vector<double>& v) {
  double m = INFINITY;
  for (double x : v) m = std::min(m, std::abs(x));
  return m;
}

class BilinearTest : public VkTest {
 protected:
  std::vector<float> get(const nn::Tensor& t) { return ctx().download<float>(t.buffer()); }

  void check_case(const Case& c, nn::GemmVariant v) {
    SCOPED_TRACE(name(c));
    const Inputs in(c);
    nn::Tensor x1 = upload(c.x1(), in.x1, "x1"), x2 = upload(c.x2(), in.x2, "x2"), w = upload(c.w(), in.w, "w");
    nn::Tensor b = upload({c.out}, in.b, "b"), dy = upload(c.y(), in.dy, "dy"), y(ctx(), c.y(), "y");
    nn::Tensor dx1(ctx(), c.x1(), "dx1"), dx2(ctx(), c.x2(), "dx2"), dw(ctx(), c.w(), "dw"), db(ctx(), {c.out}, "db");
    rt::Graph g(ctx());
    const nn::BilinearParams p{c.activation, v};
    nn::bilinear_forward(g, x1, x2, w, b, y, p);
    nn::bilinear_backward(g, x1, x2, w, dy, {dx1, dx2, dw, db}, p);
    g.run();
    const auto want =
        nn::bilinear_backward_reference(to_double(in.x1), to_double(in.x2), to_double(in.w), c.w(), to_double(in.dy));
    // fp32 sums of up to I*J = 1536 products (dx1 and dx2 through two sums): relative L2 below 1e-5.
    const double tol = 1e-5;
    EXPECT_LT(rel_l2(get(y), nn::bilinear_forward_reference(to_double(in.x1), to_double(in.x2), to_double(in.w), c.w(),
                                                            to_double(in.b), c.activation)),
              tol);
    EXPECT_LT(rel_l2(get(dx1), want.dx1), tol);
    EXPECT_LT(rel_l2(get(dx2), want.dx2), tol);
    EXPECT_LT(rel_l2(get(dw), want.dweight), tol);
    EXPECT_LT(rel_l2(get(db), want.dbias), tol);
  }

  void check_all(nn::GemmVariant v) {
    check_case({1, 1, 1, 1, Activation::None}, v);
    check_case({3, 5, 3, 7, Activation::Relu}, v);
    check_case({4, 6, 5, 9, Activation::Tanh}, v);
    check_case({2, 512, 3, 512, Activation::Relu}, v);   // rotator, RNN-16 batch
    check_case({32, 512, 3, 512, Activation::Relu}, v);  // rotator, paper batch
  }
};

TEST_F(BilinearTest, MatchesTheReferenceWithLanes) { check_all(nn::GemmVariant::Lanes); }
TEST_F(BilinearTest, MatchesTheReferenceWithTiled) { check_all(nn::GemmVariant::Tiled); }
TEST_F(BilinearTest, MatchesTheReferenceWithColumns) { check_all(nn::GemmVariant::Columns); }

// Every gradient on buffers holding values: each adds to them by its own flag.
TEST_F(BilinearTest, GradientsAccumulateByTheirFlags) {
  for (const std::uint32_t batch : {3u, 32u}) {  // linear's weight gradient: rank update, GEMM
    const Case c{batch, 8, 3, 7, Activation::None};
    const Inputs in(c, 10);
    const auto before1 = random_floats(nn::numel(c.x1()), 20), before2 = random_floats(nn::numel(c.x2()), 21);
    const auto before_w = random_floats(nn::numel(c.w()), 22), before_b = random_floats(c.out, 23);
    const auto want =
        nn::bilinear_backward_reference(to_double(in.x1), to_double(in.x2), to_double(in.w), c.w(), to_double(in.dy));
    for (int flags = 1; flags < 8; ++flags) {
      const bool a1 = flags & 1, a2 = flags & 2, aw = flags & 4;
      SCOPED_TRACE("batch " + std::to_string(batch) + " flags " + std::to_string(flags));
      nn::Tensor x1 = upload(c.x1(), in.x1, "x1"), x2 = upload(c.x2(), in.x2, "x2"), w = upload(c.w(), in.w, "w");
      nn::Tensor dy = upload(c.y(), in.dy, "dy"), dx1 = upload(c.x1(), before1, "dx1");
      nn::Tensor dx2 = upload(c.x2(), before2, "dx2"), dw = upload(c.w(), before_w, "dw");
      nn::Tensor db = upload({c.out}, before_b, "db");
      rt::Graph g(ctx());
      nn::bilinear_backward(g, x1, x2, w, dy, {dx1, dx2, dw, db, a1, a2, aw});
      g.run();
      auto plus = [](std::vector<double> v, const std::vector<float>& add, bool yes) {
        for (std::size_t i = 0; i < v.size(); ++i) v[i] += yes ? add[i] : 0.0;
        return v;
      };
      EXPECT_LT(rel_l2(get(dx1), plus(want.dx1, before1, a1)), 1e-5);
      EXPECT_LT(rel_l2(get(dx2), plus(want.dx2, before2, a2)), 1e-5);
      EXPECT_LT(rel_l2(get(dw), plus(want.dweight, before_w, aw)), 1e-5);
      EXPECT_LT(rel_l2(get(db), plus(want.dbias, before_b, aw)), 1e-5);
    }
  }
}

// Empty views are gradients not wanted: the rotator's (no dx2: the action is an input),
// a frozen layer's (dx1 only), a bias alone.
TEST_F(BilinearTest, ComputesOnlyTheWantedGradients) {
  const Case c{3, 5, 3, 7, Activation::None};
  const Inputs in(c, 30);
  const auto want =
      nn::bilinear_backward_reference(to_double(in.x1), to_double(in.x2), to_double(in.w), c.w(), to_double(in.dy));
  nn::Tensor x1 = upload(c.x1(), in.x1, "x1"), x2 = upload(c.x2(), in.x2, "x2"), w = upload(c.w(), in.w, "w");
  nn::Tensor dy = upload(c.y(), in.dy, "dy"), dx1(ctx(), c.x1(), "dx1"), dw(ctx(), c.w(), "dw");
  nn::Tensor db(ctx(), {c.out}, "db");
  {
    rt::Graph g(ctx());
    nn::bilinear_backward(g, x1, x2, w, dy, {.dx1 = dx1, .dweight = dw, .dbias = db});
    g.run();
    EXPECT_LT(rel_l2(get(dx1), want.dx1), 1e-5);
    EXPECT_LT(rel_l2(get(dw), want.dweight), 1e-5);
    EXPECT_LT(rel_l2(get(db), want.dbias), 1e-5);
  }
  ctx().upload(dx1.buffer(), std::vector<float>(15, 0.0f));
  ctx().upload(db.buffer(), std::vector<float>(7, 0.0f));
  {
    rt::Graph g(ctx());
    nn::bilinear_backward(g, x1, x2, w, dy, {.dx1 = dx1});
    nn::bilinear_backward(g, x1, x2, w, dy, {.dbias = db});
    g.run();
    EXPECT_LT(rel_l2(get(dx1), want.dx1), 1e-5);
    EXPECT_LT(rel_l2(get(db), want.dbias), 1e-5);
  }
  rt::Graph none(ctx());
  nn::bilinear_backward(none, x1, x2, w, dy, {});
  EXPECT_EQ(none.node_count(), 0u);
}

// d/dparams sum(r * y) by central differences of the double forward, against the double
// backward. Each parameter enters linearly, so the differences are exact up to rounding.
TEST(BilinearReference, BackwardMatchesFiniteDifferences) {
  const Case c{3, 5, 3, 7, Activation::None};
  const Inputs in(c, 40);
  auto x1 = to_double(in.x1), x2 = to_double(in.x2), w = to_double(in.w), b = to_double(in.b);
  const auto r = to_double(in.dy);
  auto loss = [&] { return dot(r, nn::bilinear_forward_reference(x1, x2, w, c.w(), b, Activation::None)); };
  const auto g = nn::bilinear_backward_reference(x1, x2, w, c.w(), r);
  for (std::size_t i = 0; i < x1.size(); ++i) EXPECT_NEAR(central_difference(loss, x1, i), g.dx1[i], 1e-8) << i;
  for (std::size_t i = 0; i < x2.size(); ++i) EXPECT_NEAR(central_difference(loss, x2, i), g.dx2[i], 1e-8) << i;
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(central_difference(loss, w, i), g.dweight[i], 1e-8) << i;
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(central_difference(loss, b, i), g.dbias[i], 1e-8) << i;
}

// The device's relu layer, its dy from activation_backward, against central differences
// of the double forward of sum(r * relu(bilinear)): fp32 gradients, relative L2 below 1e-5.
TEST_F(BilinearTest, DeviceGradientsMatchFiniteDifferences) {
  const Case c{3, 5, 3, 7, Activation::Relu};
  const Inputs in(c, 50);
  auto x1 = to_double(in.x1), x2 = to_double(in.x2), w = to_double(in.w), b = to_double(in.b);
  const auto r = to_double(in.dy);
  // Differences of step 1e-5 move a pre-activation by under 1e-4: never across the kink.
  ASSERT_GT(smallest_magnitude(nn::bilinear_forward_reference(x1, x2, w, c.w(), b, Activation::None)), 1e-3);
  auto loss = [&] { return dot(r, nn::bilinear_forward_reference(x1, x2, w, c.w(), b, Activation::Relu)); };
  nn::Tensor t1 = upload(c.x1(), in.x1, "x1"), t2 = upload(c.x2(), in.x2, "x2"), tw = upload(c.w(), in.w, "w");
  nn::Tensor tb = upload({c.out}, in.b, "b"), tr = upload(c.y(), in.dy, "r"), y(ctx(), c.y(), "y");
  nn::Tensor dy(ctx(), c.y(), "dy"), dx1(ctx(), c.x1(), "dx1"), dx2(ctx(), c.x2(), "dx2"), dw(ctx(), c.w(), "dw");
  nn::Tensor db(ctx(), {c.out}, "db");
  rt::Graph g(ctx());
  nn::bilinear_forward(g, t1, t2, tw, tb, y, {Activation::Relu});
  nn::activation_backward(g, Activation::Relu, y, tr, dy);
  nn::bilinear_backward(g, t1, t2, tw, dy, {dx1, dx2, dw, db});
  g.run();
  auto differences = [&](std::vector<double>& v) {
    std::vector<double> d(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) d[i] = central_difference(loss, v, i);
    return d;
  };
  EXPECT_LT(rel_l2(get(dx1), differences(x1)), 1e-5);
  EXPECT_LT(rel_l2(get(dx2), differences(x2)), 1e-5);
  EXPECT_LT(rel_l2(get(dw), differences(w)), 1e-5);
  EXPECT_LT(rel_l2(get(db), differences(b)), 1e-5);
}

// Two rotator steps h1 = relu(B(h0, a0)), h2 = relu(B(h1, a1)) with one-hot actions and
// shared weights: the second step's backward accumulates the weight gradients and chains
// dh1 into the first's. Against central differences of sum(r * h2) in double.
TEST_F(BilinearTest, UnrolledRotatorStepsSumTheSharedWeightGradients) {
  const std::uint32_t B = 3, H = 6, A = 3;
  const nn::Shape hs{B, H}, as{B, A}, ws{H, H, A};
  const auto h0f = random_floats(B * H, 60), wf = random_floats(H * H * A, 61, -0.5f, 0.5f);
  const auto bf = random_floats(H, 62, 0.0f, 0.5f), rf = random_floats(B * H, 63);
  std::vector<float> a0f(B * A, 0.0f), a1f(B * A, 0.0f);
  for (std::uint32_t b = 0; b < B; ++b) a0f[b * A + b % A] = a1f[b * A + (b + 1) % A] = 1.0f;
  auto h0 = to_double(h0f), w = to_double(wf), bias = to_double(bf);
  const auto a0 = to_double(a0f), a1 = to_double(a1f), r = to_double(rf);
  auto step = [&](const std::vector<double>& h, const std::vector<double>& a, Activation f) {
    return nn::bilinear_forward_reference(h, a, w, ws, bias, f);
  };
  const auto h1 = step(h0, a0, Activation::Relu);
  // Both steps' pre-activations off relu's kink.
  ASSERT_GT(smallest_magnitude(step(h0, a0, Activation::None)), 1e-3);
  ASSERT_GT(smallest_magnitude(step(h1, a1, Activation::None)), 1e-3);
  auto loss = [&] { return dot(r, step(step(h0, a0, Activation::Relu), a1, Activation::Relu)); };

  nn::Tensor th0 = upload(hs, h0f, "h0"), ta0 = upload(as, a0f, "a0"), ta1 = upload(as, a1f, "a1");
  nn::Tensor tw = upload(ws, wf, "w"), tb = upload({H}, bf, "b"), tr = upload(hs, rf, "r");
  nn::Tensor th1(ctx(), hs, "h1"), th2(ctx(), hs, "h2"), dy2(ctx(), hs, "dy2"), dh1(ctx(), hs, "dh1");
  nn::Tensor dh0(ctx(), hs, "dh0"), dw(ctx(), ws, "dw"), db(ctx(), {H}, "db");
  rt::Graph g(ctx());
  const nn::BilinearParams relu{Activation::Relu};
  nn::bilinear_forward(g, th0, ta0, tw, tb, th1, relu);
  nn::bilinear_forward(g, th1, ta1, tw, tb, th2, relu);
  nn::activation_backward(g, Activation::Relu, th2, tr, dy2);
  nn::bilinear_backward(g, th1, ta1, tw, dy2, {.dx1 = dh1, .dweight = dw, .dbias = db});
  nn::activation_backward(g, Activation::Relu, th1, dh1, dh1);
  nn::bilinear_backward(g, th0, ta0, tw, dh1, {.dx1 = dh0, .dweight = dw, .dbias = db, .accumulate_weight = true});
  g.run();
  auto differences = [&](std::vector<double>& v) {
    std::vector<double> d(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) d[i] = central_difference(loss, v, i);
    return d;
  };
  EXPECT_LT(rel_l2(get(dh0), differences(h0)), 1e-5);
  EXPECT_LT(rel_l2(get(dw), differences(w)), 1e-5);
  EXPECT_LT(rel_l2(get(db), differences(bias)), 1e-5);
}

TEST_F(VkTest, BilinearRejectsMismatchedShapes) {
  nn::Tensor x1(ctx(), {3, 5}, "x1"), x2(ctx(), {3, 3}, "x2"), w(ctx(), {7, 5, 3}, "w"), y(ctx(), {3, 7}, "y");
  nn::Tensor flat(ctx(), {7, 15}, "flat"), b(ctx(), {7}, "b"), x2b(ctx(), {2, 3}, "x2b"), x2j(ctx(), {3, 4}, "x2j");
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x1, x2, flat, b, y); }),
            "bilinear_forward: weight has shape [7, 15], expected [O, I, J]");
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x2, x2, w, b, y); }),
            "bilinear_forward: x1 has shape [3, 3], expected [B, 5] for weight [7, 5, 3]");
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x1, x2b, w, b, y); }),
            "bilinear_forward: x2 has shape [2, 3], expected [3, 3] for x1 [3, 5] and weight [7, 5, 3]");
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x1, x2j, w, b, y); }),
            "bilinear_forward: x2 has shape [3, 4], expected [3, 3] for x1 [3, 5] and weight [7, 5, 3]");
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x1, x2, w, b, x1); }),
            "bilinear_forward: y has shape [3, 5], expected [3, 7]");
  EXPECT_EQ(error_of([&] { nn::bilinear_forward(g, x1, x2, w, x2, y); }),
            "bilinear_forward: bias has shape [3, 3], expected [7]");
  EXPECT_EQ(error_of([&] { nn::bilinear_backward(g, x1, x2, w, x1, {}); }),
            "bilinear_backward: dy has shape [3, 5], expected [3, 7]");
  EXPECT_EQ(error_of([&] { nn::bilinear_backward(g, x1, x2, w, y, {.dx2 = x1}); }),
            "bilinear_backward: dx2 has shape [3, 5], expected [3, 3]");
  EXPECT_EQ(error_of([&] { nn::bilinear_backward(g, x1, x2, w, y, {.dweight = flat}); }),
            "bilinear_backward: dweight has shape [7, 15], expected [7, 5, 3]");
  EXPECT_EQ(g.node_count(), 0u);
}

}  // namespace
}  // namespace ptn::test
