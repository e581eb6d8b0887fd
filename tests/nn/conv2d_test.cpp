// conv2d forward and backward against the double-precision reference, for every
// GEMM variant; finite-difference checks of the reference; determinism.
#include <cstring>

#include "nn/conv2d.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  nn::Shape x, w;
  nn::Conv2dParams p;
};

nn::Conv2dParams params(std::uint32_t sh, std::uint32_t sw, std::uint32_t ph, std::uint32_t pw,
                        nn::Activation a = nn::Activation::None) {
  nn::Conv2dParams p;
  p.stride = {sh, sw};
  p.padding = {ph, pw};
  p.activation = a;
  return p;
}

// The paper's encoder layers (at batch 1 and 2 to keep the double reference quick),
// and odd shapes: sizes that are no multiple of any tile, every stride/padding mix.
std::vector<Case> cases() {
  using A = nn::Activation;
  return {
      {{6, 3, 64, 64}, {64, 3, 5, 5}, params(2, 2, 2, 2, A::Relu)},       // conv1
      {{2, 64, 32, 32}, {128, 64, 5, 5}, params(2, 2, 2, 2, A::Relu)},    // conv2
      {{1, 128, 16, 16}, {256, 128, 5, 5}, params(2, 2, 2, 2, A::Relu)},  // conv3
      {{2, 3, 13, 11}, {5, 3, 3, 4}, params(2, 1, 1, 2)},
      {{3, 7, 9, 10}, {11, 7, 3, 3}, params(1, 1, 0, 0, A::Tanh)},
      {{1, 2, 7, 7}, {3, 2, 7, 7}, params(1, 1, 0, 0, A::Sigmoid)},
      {{2, 5, 17, 6}, {9, 5, 2, 5}, params(3, 2, 0, 1)},
      // The rotator's decoder layers (3 and 1 output channels) and stride 1 with unequal
      // pads, whose backward-data is the flipped gather.
      {{2, 16, 16, 16}, {3, 16, 5, 5}, params(1, 1, 2, 2, A::Tanh)},
      {{1, 8, 12, 12}, {1, 8, 5, 5}, params(1, 1, 2, 2, A::Sigmoid)},
      {{2, 4, 9, 8}, {5, 4, 5, 3}, params(1, 1, 1, 2)},
  };
}

struct Device {
  nn::Tensor x, w, b, y, dy, dx, dw, db;
};

class Conv2dTest : public VkTest {
 protected:
  void check_case(const Case& c, nn::GemmVariant variant) {
    SCOPED_TRACE("x " + nn::to_string(c.x) + " w " + nn::to_string(c.w) + " variant " +
                 std::to_string(static_cast<int>(variant)));
    nn::Conv2dParams p = c.p;
    p.variant = variant;
    const nn::Shape ys = nn::conv2d_output_shape(c.x, c.w, p);
    const auto x = random_floats(nn::numel(c.x), 1), w = random_floats(nn::numel(c.w), 2, -0.2f, 0.2f);
    const auto b = random_floats(c.w[0], 3), dy = random_floats(nn::numel(ys), 4);
    Device d{{ctx(), c.x, "x"}, {ctx(), c.w, "w"},  {ctx(), {c.w[0]}, "b"}, {ctx(), ys, "y"},
             {ctx(), ys, "dy"}, {ctx(), c.x, "dx"}, {ctx(), c.w, "dw"},     {ctx(), {c.w[0]}, "db"}};
    ctx().upload(d.x.buffer(), x);
    ctx().upload(d.w.buffer(), w);
    ctx().upload(d.b.buffer(), b);
    ctx().upload(d.dy.buffer(), dy);
    rt::Graph g(ctx());
    nn::conv2d_forward(g, d.x, d.w, d.b, d.y, p);
    nn::conv2d_backward_data(g, d.dy, d.w, d.dx, p);
    nn::conv2d_backward_weight(g, d.x, d.dy, d.dw, d.db, p);
    g.run();

    // fp32 sums of up to 3200 products: relative L2 error below 1e-5.
    const double tol = 1e-5;
    EXPECT_LT(rel_l2(ctx().download<float>(d.y.buffer()),
                     nn::conv2d_forward_reference(to_double(x), c.x, to_double(w), c.w, to_double(b), p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(d.dx.buffer()),
                     nn::conv2d_backward_data_reference(to_double(dy), c.x, to_double(w), c.w, p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(d.dw.buffer()),
                     nn::conv2d_backward_weight_reference(to_double(x), c.x, to_double(dy), c.w, p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(d.db.buffer()), channel_sums(dy, ys[1], std::size_t{ys[2]} * ys[3])), tol);
  }
};

TEST_F(Conv2dTest, MatchesReferenceWithLanes) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Lanes);
}

// The lanes variant where inputs cannot be texel buffers: the storage-buffer build, on every
// case but the paper's layers (the same code at sizes the texel builds cover, and most of
// this test's time: on lavapipe each storage-buffer load is a loop over the lanes).
TEST_F(Conv2dTest, MatchesReferenceWithLanesFromStorageBuffers) {
  lower_limits("texel_buffer_elements=1");
  const std::vector<Case> all = cases();
  for (std::size_t i = 3; i < all.size(); ++i) check_case(all[i], nn::GemmVariant::Lanes);
}

TEST_F(Conv2dTest, MatchesReferenceWithTiled) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Tiled);
}

TEST_F(Conv2dTest, MatchesReferenceWithColumns) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Columns);
}

// dy's rows 4 KiB apart (32 x 32 positions): the lanes weight gradient reads a copy with
// longer rows (nn/conv_gemm.cpp), the same terms in the same order as the storage build.
TEST_F(Conv2dTest, PaddedRowsGiveTheSameBits) {
  const nn::Shape xs{2, 8, 32, 32}, ws{8, 8, 5, 5};  // 200 columns of the weight gradient
  nn::Conv2dParams p = params(1, 1, 2, 2);
  p.variant = nn::GemmVariant::Lanes;
  const nn::Shape ys = nn::conv2d_output_shape(xs, ws, p);
  const auto x = random_floats(nn::numel(xs), 10), dy = random_floats(nn::numel(ys), 11);
  auto run = [&](bool want_copy) {
    nn::Tensor tx(ctx(), xs, "x"), tdy(ctx(), ys, "dy"), tdw(ctx(), ws, "dw");
    ctx().upload(tx.buffer(), x);
    ctx().upload(tdy.buffer(), dy);
    rt::Graph g(ctx());
    nn::conv2d_backward_weight(g, tx, tdy, tdw, {}, p);
    g.run();
    bool copied = false;
    for (const rt::NodeProfile& n : g.profile()) copied = copied || n.name.ends_with(" padded");
    EXPECT_EQ(copied, want_copy);
    return ctx().download<float>(tdw.buffer());
  };
  const auto padded = run(true);
  EXPECT_LT(rel_l2(padded, nn::conv2d_backward_weight_reference(to_double(x), xs, to_double(dy), ws, p)), 1e-5);
  lower_limits("texel_buffer_elements=1");
  const auto storage = run(false);
  ASSERT_EQ(padded.size(), storage.size());
  EXPECT_EQ(std::memcmp(padded.data(), storage.data(), padded.size() * sizeof(float)), 0);
}

// The backward references are the gradients of the forward one: central differences
// of L = sum(r * y) in double precision agree to 1e-7 relative.
TEST(Conv2dReference, BackwardMatchesFiniteDifferences) {
  const nn::Shape xs{2, 3, 6, 5}, ws{4, 3, 3, 2};
  const nn::Conv2dParams p = params(2, 1, 1, 1);
  const nn::Shape ys = nn::conv2d_output_shape(xs, ws, p);
  auto x = to_double(random_floats(nn::numel(xs), 5)), w = to_double(random_floats(nn::numel(ws), 6));
  const auto r = to_double(random_floats(nn::numel(ys), 7));
  auto loss = [&] { return dot(r, nn::conv2d_forward_reference(x, xs, w, ws, {}, p)); };
  const auto dx = nn::conv2d_backward_data_reference(r, xs, w, ws, p);
  const auto dw = nn::conv2d_backward_weight_reference(x, xs, r, ws, p);
  for (std::size_t i = 0; i < x.size(); i += 7)
    EXPECT_NEAR(central_difference(loss, x, i), dx[i], 1e-7 * (1 + std::abs(dx[i]))) << i;
  for (std::size_t i = 0; i < w.size(); i += 3)
    EXPECT_NEAR(central_difference(loss, w, i), dw[i], 1e-7 * (1 + std::abs(dw[i]))) << i;
}

TEST_F(Conv2dTest, RepeatedRunsAreBitIdentical) {
  const nn::Shape xs{2, 8, 12, 12}, ws{16, 8, 5, 5};
  const nn::Conv2dParams p = params(2, 2, 2, 2, nn::Activation::Relu);
  const nn::Shape ys = nn::conv2d_output_shape(xs, ws, p);
  nn::Tensor x(ctx(), xs, "x"), w(ctx(), ws, "w"), y(ctx(), ys, "y"), dx(ctx(), xs, "dx"), dw(ctx(), ws, "dw");
  ctx().upload(x.buffer(), random_floats(nn::numel(xs), 8));
  ctx().upload(w.buffer(), random_floats(nn::numel(ws), 9));
  rt::Graph g(ctx());
  nn::conv2d_forward(g, x, w, {}, y, p);
  nn::conv2d_backward_data(g, y, w, dx, p);
  nn::conv2d_backward_weight(g, x, y, dw, {}, p);
  g.run();
  const auto y1 = ctx().download<float>(y.buffer()), dx1 = ctx().download<float>(dx.buffer()),
             dw1 = ctx().download<float>(dw.buffer());
  g.run();
  EXPECT_EQ(std::memcmp(y1.data(), ctx().download<float>(y.buffer()).data(), y1.size() * 4), 0);
  EXPECT_EQ(std::memcmp(dx1.data(), ctx().download<float>(dx.buffer()).data(), dx1.size() * 4), 0);
  EXPECT_EQ(std::memcmp(dw1.data(), ctx().download<float>(dw.buffer()).data(), dw1.size() * 4), 0);
}

TEST_F(VkTest, Conv2dRejectsMismatchedShapes) {
  nn::Tensor x(ctx(), {1, 3, 8, 8}, "x"), w(ctx(), {4, 2, 3, 3}, "w"), y(ctx(), {1, 4, 6, 6}, "y");
  rt::Graph g(ctx());
  EXPECT_NE(error_of([&] { nn::conv2d_forward(g, x, w, {}, y, {}); }).find("x has 3 channels, weight expects 2"),
            std::string::npos);
  nn::Tensor w3(ctx(), {4, 3, 3, 3}, "w3"), y5(ctx(), {1, 4, 5, 5}, "y5");
  EXPECT_NE(error_of([&] {
              nn::conv2d_forward(g, x, w3, {}, y5, {});
            }).find("y has shape [1, 4, 5, 5], expected [1, 4, 6, 6]"),
            std::string::npos);
}

}  // namespace
}  // namespace ptn::test
