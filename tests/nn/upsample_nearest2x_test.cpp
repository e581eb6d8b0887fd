// upsample_nearest2x against the double-precision reference (the forward, a copy, exactly;
// the backward's sums of 4 floats within 1e-6), with accumulation, on the float path (W
// no multiple of 4) and the vec4 path, finite differences of the forward, a lowered
// workgroup count, and the shape errors.
#include "nn/upsample_nearest2x.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

// One element; odd sizes (the float path); rows of whole vec4s (the vec4 path); a decoder layer.
const std::vector<nn::Shape> kShapes = {{1, 1, 1, 1}, {3, 5, 7, 9}, {2, 3, 5, 6}, {2, 3, 4, 8}, {4, 32, 8, 8}};

// Sums of 4 values in [-1, 1), plus one for accumulation: 4 roundings of results below 8
// in float, each within 2^-22 / 2, so 1e-6 absolute holds with room.
constexpr double kSumTolerance = 1e-6;

class UpsampleNearest2xTest : public VkTest {
 protected:
  std::vector<float> forward(const nn::Shape& s, const std::vector<float>& x) {
    nn::Tensor xt = upload(s, x, "x"), yt(ctx(), nn::upsample_nearest2x_shape(s), "y");
    rt::Graph g(ctx());
    nn::upsample_nearest2x_forward(g, xt, yt);
    g.run();
    return ctx().download<float>(yt.buffer());
  }

  // dx for dy, or dx0 + dx where dx0 is given (accumulate).
  std::vector<float> backward(const nn::Shape& s, const std::vector<float>& dy,
                              const std::vector<float>* dx0 = nullptr) {
    nn::Tensor dyt = upload(nn::upsample_nearest2x_shape(s), dy, "dy"), dxt(ctx(), s, "dx");
    if (dx0) ctx().upload(dxt.buffer(), *dx0);
    rt::Graph g(ctx());
    nn::upsample_nearest2x_backward(g, dyt, dxt, dx0 != nullptr);
    g.run();
    return ctx().download<float>(dxt.buffer());
  }

  // Forward and backward (plain and accumulating) against the references.
  void expect_matches_reference(const nn::Shape& s, std::uint32_t seed) {
    SCOPED_TRACE(nn::to_string(s));
    const std::size_t n = nn::numel(s);
    const auto x = random_floats(n, seed), dy = random_floats(4 * n, seed + 1), dx0 = random_floats(n, seed + 2);
    std::vector<double> y(4 * n), dx(n);
    nn::upsample_nearest2x_forward_reference(to_double(x), s, y);
    nn::upsample_nearest2x_backward_reference(to_double(dy), s, dx);
    const auto got_y = forward(s, x), got_dx = backward(s, dy), got_acc = backward(s, dy, &dx0);
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_EQ(got_y[i], y[i]) << "y[" << i << "]";
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(got_dx[i], dx[i], kSumTolerance) << "dx[" << i << "]";
      ASSERT_NEAR(got_acc[i], dx0[i] + dx[i], kSumTolerance) << "dx[" << i << "] accumulated";
    }
  }
};

TEST_F(UpsampleNearest2xTest, ForwardAndBackwardMatchTheReference) {
  std::uint32_t seed = 1;
  for (const nn::Shape& s : kShapes) expect_matches_reference(s, seed += 3);
}

// Pre-training's first decoder layer, [32, 256, 8, 8] -> [32, 256, 16, 16], the vec4 path.
TEST_F(UpsampleNearest2xTest, PretrainingDecoderSizeMatchesTheReference) {
  expect_matches_reference({32, 256, 8, 8}, 20);
}

// Forward, then three backward passes into one dx in one graph, the last from the forward's
// output: the graph orders each after the one before. Three sums below 12 accumulated: within 2e-6.
TEST_F(UpsampleNearest2xTest, AccumulatesOverPassesInOneGraph) {
  const nn::Shape s{2, 3, 4, 8};
  const std::size_t n = nn::numel(s);
  const auto x = random_floats(n, 25), dy1 = random_floats(4 * n, 26), dy2 = random_floats(4 * n, 27);
  const nn::Shape ys = nn::upsample_nearest2x_shape(s);
  nn::Tensor xt = upload(s, x, "x"), yt(ctx(), ys, "y"), d1 = upload(ys, dy1, "dy1"), d2 = upload(ys, dy2, "dy2");
  nn::Tensor dx(ctx(), s, "dx");
  rt::Graph g(ctx());
  nn::upsample_nearest2x_forward(g, xt, yt);
  nn::upsample_nearest2x_backward(g, d1, dx);
  nn::upsample_nearest2x_backward(g, d2, dx, true);
  nn::upsample_nearest2x_backward(g, yt, dx, true);
  g.run();
  std::vector<double> y(4 * n), a(n), b(n), c(n);
  nn::upsample_nearest2x_forward_reference(to_double(x), s, y);
  nn::upsample_nearest2x_backward_reference(to_double(dy1), s, a);
  nn::upsample_nearest2x_backward_reference(to_double(dy2), s, b);
  nn::upsample_nearest2x_backward_reference(y, s, c);
  const auto got = ctx().download<float>(dx.buffer());
  for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(got[i], a[i] + b[i] + c[i], 2 * kSumTolerance) << i;
}

// d/dx sum(r * y) of the double reference by central differences, step 0.25: the forward
// is linear, so only the rounding of the sums (below 1e-13) separates them.
TEST_F(UpsampleNearest2xTest, ReferenceBackwardMatchesFiniteDifferences) {
  const nn::Shape s{2, 3, 5, 6};
  const std::size_t n = nn::numel(s);
  std::vector<double> x = to_double(random_floats(n, 30)), r = to_double(random_floats(4 * n, 31)), dx(n);
  nn::upsample_nearest2x_backward_reference(r, s, dx);
  const auto loss = [&] {
    std::vector<double> y(4 * n);
    nn::upsample_nearest2x_forward_reference(x, s, y);
    return dot(r, y);
  };
  for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(dx[i], central_difference(loss, x, i, 0.25), 1e-12) << i;
}

// The device's backward against central differences of sum(r * y) over the device's
// forward, for a sample of x (corners of rows and planes, the middle, the last), on both
// paths. y copies x exactly and the loss is summed in double, so the difference is r's
// sum over the block up to 1e-12; the device adds it in float: within kSumTolerance.
TEST_F(UpsampleNearest2xTest, DeviceBackwardMatchesFiniteDifferencesOfTheDeviceForward) {
  for (const nn::Shape& s : {nn::Shape{3, 5, 7, 9}, nn::Shape{2, 3, 4, 8}}) {
    SCOPED_TRACE(nn::to_string(s));
    const std::size_t n = nn::numel(s), w = s[3], plane = s[2] * w;
    const auto x = random_floats(n, 40), r = random_floats(4 * n, 41);
    const auto dx = backward(s, r);
    for (std::size_t i : {std::size_t{0}, w - 1, w, plane - 1, plane, n / 2, n - 1}) {
      std::vector<float> xp = x, xm = x;
      xp[i] += 0.25f;
      xm[i] -= 0.25f;
      const double fd = (dot(to_double(r), to_double(forward(s, xp))) - dot(to_double(r), to_double(forward(s, xm)))) /
                        (double(xp[i]) - xm[i]);
      ASSERT_NEAR(dx[i], fd, kSumTolerance) << "x[" << i << "]";
    }
  }
}

// With 2 workgroups a dispatch, each invocation loops over many units.
TEST_F(UpsampleNearest2xTest, FewWorkgroupsLoopOverTheRest) {
  lower_limits("workgroup_count=2");
  expect_matches_reference({3, 5, 7, 9}, 50);
  expect_matches_reference({2, 3, 4, 8}, 53);
}

TEST_F(UpsampleNearest2xTest, TooManyLoopTripsAreRejected) {
  lower_limits("workgroup_count=1,loop_iterations=10");
  nn::Tensor x(ctx(), {1, 1, 64, 65}, "x"), y(ctx(), {1, 1, 128, 130}, "y");
  rt::Graph g(ctx());
  // 65 trips with workgroups of 64; the count depends on the workgroup size the device allows.
  const std::string error = error_of([&] { nn::upsample_nearest2x_forward(g, x, y); });
  EXPECT_EQ(error.rfind("upsample_nearest2x_forward: an invocation would loop ", 0), 0u) << error;
  EXPECT_NE(error.find("more than the device's 10"), std::string::npos) << error;
}

TEST_F(UpsampleNearest2xTest, WrongShapesAndOverlapsAreRejected) {
  nn::Tensor x(ctx(), {2, 3, 4, 5}, "x"), y(ctx(), {2, 3, 8, 10}, "y"), flat(ctx(), {120}, "flat");
  nn::Tensor big(ctx(), {2000}, "big");
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_forward(g, x, x); }),
            "upsample_nearest2x_forward: y has shape [2, 3, 4, 5], expected [2, 3, 8, 10]");
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_forward(g, flat, y); }),
            "upsample_nearest2x_forward: x has shape [120], expected [B, C, H, W] with every dimension > 0");
  const nn::TensorView empty{x.buffer().view(0, 0), {2, 0, 4, 5}};
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_forward(g, empty, y); }),
            "upsample_nearest2x_forward: x has shape [2, 0, 4, 5], expected [B, C, H, W] with every dimension > 0");
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_backward(g, x, y); }),
            "upsample_nearest2x_backward: dy has shape [2, 3, 4, 5], expected [2, 3, 16, 20]");
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_backward(g, y, flat); }),
            "upsample_nearest2x_backward: dx has shape [120], expected [B, C, H, W] with every dimension > 0");
  const nn::TensorView short_view{x.buffer().view(0, 64), {2, 3, 4, 5}};
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_forward(g, short_view, y); }),
            "upsample_nearest2x_forward: x of shape [2, 3, 4, 5] needs 480 bytes, its view has 64");
  const nn::TensorView lo{big.buffer().view(0, 480), {2, 3, 4, 5}}, hi{big.buffer().view(256, 1920), {2, 3, 8, 10}};
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_forward(g, lo, hi); }),
            "upsample_nearest2x_forward: x and y overlap");
  EXPECT_EQ(error_of([&] { nn::upsample_nearest2x_backward(g, hi, lo); }),
            "upsample_nearest2x_backward: dx and dy overlap");
  EXPECT_EQ(g.node_count(), 0u);
}

}  // namespace
}  // namespace ptn::test
