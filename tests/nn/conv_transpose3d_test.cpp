// conv_transpose3d forward and backward against the double-precision reference,
// for both GEMM variants; finite-difference checks of the reference; determinism.
#include <cstdlib>
#include <cstring>

#include "nn/conv_transpose3d.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  nn::Shape x, w;
  nn::ConvTranspose3dParams p;
};

nn::ConvTranspose3dParams params(nn::Dims3 stride, nn::Dims3 pad, nn::Dims3 out_pad = {0, 0, 0},
                                 nn::Activation a = nn::Activation::None) {
  nn::ConvTranspose3dParams p;
  p.stride = stride;
  p.padding = pad;
  p.output_padding = out_pad;
  p.activation = a;
  return p;
}

// The paper's decoder layers (reduced channels or batch where the double
// reference would be slow) and odd shapes with every stride/padding mix.
std::vector<Case> cases() {
  using A = nn::Activation;
  return {
      {{6, 64, 3, 3, 3}, {64, 32, 4, 4, 4}, params({1, 1, 1}, {0, 0, 0}, {0, 0, 0}, A::Relu)},       // deconv1 3 -> 6
      {{1, 32, 6, 6, 6}, {32, 24, 5, 5, 5}, params({2, 2, 2}, {0, 0, 0}, {0, 0, 0}, A::Relu)},       // deconv2 6 -> 15
      {{2, 24, 15, 15, 15}, {24, 1, 6, 6, 6}, params({2, 2, 2}, {1, 1, 1}, {0, 0, 0}, A::Sigmoid)},  // deconv3 -> 32
      {{2, 3, 2, 3, 4}, {3, 5, 3, 2, 3}, params({2, 1, 3}, {1, 0, 1}, {1, 0, 2})},
      {{1, 7, 5, 4, 3}, {7, 9, 1, 1, 1}, params({1, 1, 1}, {0, 0, 0})},
      {{3, 2, 4, 4, 4}, {2, 3, 3, 3, 3}, params({3, 3, 3}, {2, 2, 2}, {0, 1, 2}, A::Tanh)},
      // 35 wide: more than col2im's rows variant unrolls (nn/conv_gemm.cpp).
      {{1, 2, 2, 2, 18}, {2, 3, 2, 2, 3}, params({1, 1, 2}, {0, 0, 1})},
  };
}

class ConvTranspose3dTest : public VkTest {
 protected:
  // y, dx and dw of case `c` with the default variant, run as graph `g` (which keeps the
  // profile).
  std::vector<std::vector<float>> outputs(const Case& c, rt::Graph& g) {
    const nn::Shape ys = nn::conv_transpose3d_output_shape(c.x, c.w, c.p);
    const auto x = random_floats(nn::numel(c.x), 1), w = random_floats(nn::numel(c.w), 2, -0.2f, 0.2f);
    const auto b = random_floats(c.w[1], 3), dy = random_floats(nn::numel(ys), 4);
    nn::Tensor tx(ctx(), c.x, "x"), tw(ctx(), c.w, "w"), tb(ctx(), {c.w[1]}, "b"), ty(ctx(), ys, "y");
    nn::Tensor tdy(ctx(), ys, "dy"), tdx(ctx(), c.x, "dx"), tdw(ctx(), c.w, "dw");
    ctx().upload(tx.buffer(), x);
    ctx().upload(tw.buffer(), w);
    ctx().upload(tb.buffer(), b);
    ctx().upload(tdy.buffer(), dy);
    nn::conv_transpose3d_forward(g, tx, tw, tb, ty, c.p);
    nn::conv_transpose3d_backward_data(g, tdy, tw, tdx, c.p);
    nn::conv_transpose3d_backward_weight(g, tx, tdy, tdw, {}, c.p);
    g.run();
    return {ctx().download<float>(ty.buffer()), ctx().download<float>(tdx.buffer()),
            ctx().download<float>(tdw.buffer())};
  }
  static void expect_same_bits(const std::vector<std::vector<float>>& a, const std::vector<std::vector<float>>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t t = 0; t < a.size(); ++t) {
      SCOPED_TRACE("y dx dw " + std::to_string(t));
      ASSERT_EQ(a[t].size(), b[t].size());
      EXPECT_EQ(std::memcmp(a[t].data(), b[t].data(), a[t].size() * sizeof(float)), 0);
    }
  }

  void check_case(const Case& c, nn::GemmVariant variant) {
    SCOPED_TRACE("x " + nn::to_string(c.x) + " w " + nn::to_string(c.w) + " variant " +
                 std::to_string(static_cast<int>(variant)));
    nn::ConvTranspose3dParams p = c.p;
    p.variant = variant;
    const nn::Shape ys = nn::conv_transpose3d_output_shape(c.x, c.w, p);
    const auto x = random_floats(nn::numel(c.x), 1), w = random_floats(nn::numel(c.w), 2, -0.2f, 0.2f);
    const auto b = random_floats(c.w[1], 3), dy = random_floats(nn::numel(ys), 4);
    nn::Tensor tx(ctx(), c.x, "x"), tw(ctx(), c.w, "w"), tb(ctx(), {c.w[1]}, "b"), ty(ctx(), ys, "y");
    nn::Tensor tdy(ctx(), ys, "dy"), tdx(ctx(), c.x, "dx"), tdw(ctx(), c.w, "dw"), tdb(ctx(), {c.w[1]}, "db");
    ctx().upload(tx.buffer(), x);
    ctx().upload(tw.buffer(), w);
    ctx().upload(tb.buffer(), b);
    ctx().upload(tdy.buffer(), dy);
    rt::Graph g(ctx());
    nn::conv_transpose3d_forward(g, tx, tw, tb, ty, p);
    nn::conv_transpose3d_backward_data(g, tdy, tw, tdx, p);
    nn::conv_transpose3d_backward_weight(g, tx, tdy, tdw, tdb, p);
    g.run();

    // fp32 sums of up to a few thousand products: relative L2 error below 1e-5.
    const double tol = 1e-5;
    EXPECT_LT(rel_l2(ctx().download<float>(ty.buffer()),
                     nn::conv_transpose3d_forward_reference(to_double(x), c.x, to_double(w), c.w, to_double(b), p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdx.buffer()),
                     nn::conv_transpose3d_backward_data_reference(to_double(dy), c.x, to_double(w), c.w, p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdw.buffer()),
                     nn::conv_transpose3d_backward_weight_reference(to_double(x), c.x, to_double(dy), c.w, p)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdb.buffer()), channel_sums(dy, ys[1], nn::numel(ys) / ys[0] / ys[1])), tol);
  }
};

TEST_F(ConvTranspose3dTest, MatchesReferenceWithLanes) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Lanes);
}

// The lanes variant where inputs cannot be texel buffers: the storage-buffer build.
TEST_F(ConvTranspose3dTest, MatchesReferenceWithLanesFromStorageBuffers) {
  lower_limits("texel_buffer_elements=1");
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Lanes);
}

TEST_F(ConvTranspose3dTest, MatchesReferenceWithTiled) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Tiled);
}

TEST_F(ConvTranspose3dTest, MatchesReferenceWithColumns) {
  for (const Case& c : cases()) check_case(c, nn::GemmVariant::Columns);
}

// The builds CPU devices run by default (col2im's rows variant, from blocked columns read
// as rgba32f texels, as in the second case; the weight gradient from a channels-last copy
// of x where its positions are no multiple of 4; the backward-data from a padded copy of
// the weight where its rows are a multiple of 4 KiB, as in the first case) add the same
// terms in the same order as the storage builds they replace.
TEST_F(ConvTranspose3dTest, BuildsGiveTheSameBits) {
  const std::vector<Case> all = cases();
  bool want_padded = true;  // the first case's backward-data (162 columns, rows of 8 KiB)
  bool want_blocks = true;  // the second case's columns: blocks of 32 floats for 5 x 6 entries
  auto run = [&](const Case& c) {
    rt::Graph g(ctx());
    const auto out = outputs(c, g);
    bool padded = false;
    double col2im_bytes = 0;
    for (const rt::NodeProfile& n : g.profile()) {
      padded = padded || n.name.ends_with(" padded weight");
      if (n.name.ends_with(" col2im")) col2im_bytes = n.work.bytes;
    }
    EXPECT_EQ(padded, &c == &all.front() && want_padded);
    if (&c == &all[1]) {  // 24 x 125 rows of 216 columns, plain or in 600 x 36 blocks
      const double columns = want_blocks ? 600.0 * 36 * 32 * 4 : 3000.0 * 216 * 4;
      EXPECT_EQ(col2im_bytes, columns + 4.0 * out[0].size());  // and y
    }
    return out;
  };
  std::vector<std::vector<std::vector<float>>> results;
  for (const Case& c : all) results.push_back(run(c));
  want_padded = want_blocks = false;
  lower_limits("texel_buffer_elements=1");
  for (std::size_t i = 0; i < results.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    expect_same_bits(results[i], run(all[i]));
  }
}

// The lanes variant shares B across its lanes by shuffles or by broadcasts (PTN_GEMM_SHARE;
// by broadcasts on Mesa 25's lavapipe): the same values, so the same bits.
TEST_F(ConvTranspose3dTest, BroadcastAndShuffleGiveTheSameBits) {
  const auto run = [&](const char* share, const Case& c) {
    ::setenv("PTN_GEMM_SHARE", share, 1);
    struct Unset {
      ~Unset() { ::unsetenv("PTN_GEMM_SHARE"); }
    } unset;
    rt::Graph g(ctx());
    return outputs(c, g);
  };
  const std::vector<Case> all = cases();
  for (std::size_t i = 0; i < all.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    expect_same_bits(run("shuffle", all[i]), run("broadcast", all[i]));
  }
  EXPECT_NE(error_of([&] { run("fast", all[0]); }).find("PTN_GEMM_SHARE is \"fast\"; expected shuffle or broadcast"),
            std::string::npos);
}

TEST(ConvTranspose3dReference, OutputShapesFollowPyTorch) {
  nn::ConvTranspose3dParams p;
  EXPECT_EQ(nn::conv_transpose3d_output_shape({6, 512, 3, 3, 3}, {512, 256, 4, 4, 4}, p), (nn::Shape{6, 256, 6, 6, 6}));
  p.stride = {2, 2, 2};
  EXPECT_EQ(nn::conv_transpose3d_output_shape({6, 256, 6, 6, 6}, {256, 96, 5, 5, 5}, p),
            (nn::Shape{6, 96, 15, 15, 15}));
  p.padding = {1, 1, 1};
  EXPECT_EQ(nn::conv_transpose3d_output_shape({6, 96, 15, 15, 15}, {96, 1, 6, 6, 6}, p), (nn::Shape{6, 1, 32, 32, 32}));
}

// Central differences of L = sum(r * y) in double precision agree to 1e-7 relative.
TEST(ConvTranspose3dReference, BackwardMatchesFiniteDifferences) {
  const nn::Shape xs{2, 3, 3, 2, 3}, ws{3, 2, 3, 2, 4};
  const nn::ConvTranspose3dParams p = params({2, 1, 2}, {1, 0, 1}, {1, 0, 0});
  const nn::Shape ys = nn::conv_transpose3d_output_shape(xs, ws, p);
  auto x = to_double(random_floats(nn::numel(xs), 5)), w = to_double(random_floats(nn::numel(ws), 6));
  const auto r = to_double(random_floats(nn::numel(ys), 7));
  auto loss = [&] { return dot(r, nn::conv_transpose3d_forward_reference(x, xs, w, ws, {}, p)); };
  const auto dx = nn::conv_transpose3d_backward_data_reference(r, xs, w, ws, p);
  const auto dw = nn::conv_transpose3d_backward_weight_reference(x, xs, r, ws, p);
  for (std::size_t i = 0; i < x.size(); i += 5)
    EXPECT_NEAR(central_difference(loss, x, i), dx[i], 1e-7 * (1 + std::abs(dx[i]))) << i;
  for (std::size_t i = 0; i < w.size(); i += 3)
    EXPECT_NEAR(central_difference(loss, w, i), dw[i], 1e-7 * (1 + std::abs(dw[i]))) << i;
}

TEST_F(VkTest, ConvTranspose3dRepeatedRunsAreBitIdentical) {
  const nn::Shape xs{2, 8, 4, 4, 4}, ws{8, 4, 5, 5, 5};
  nn::ConvTranspose3dParams p = params({2, 2, 2}, {0, 0, 0}, {0, 0, 0}, nn::Activation::Relu);
  const nn::Shape ys = nn::conv_transpose3d_output_shape(xs, ws, p);
  nn::Tensor x(ctx(), xs, "x"), w(ctx(), ws, "w"), y(ctx(), ys, "y"), dx(ctx(), xs, "dx"), dw(ctx(), ws, "dw");
  ctx().upload(x.buffer(), random_floats(nn::numel(xs), 8));
  ctx().upload(w.buffer(), random_floats(nn::numel(ws), 9));
  rt::Graph g(ctx());
  nn::conv_transpose3d_forward(g, x, w, {}, y, p);
  nn::conv_transpose3d_backward_data(g, y, w, dx, p);
  nn::conv_transpose3d_backward_weight(g, x, y, dw, {}, p);
  std::vector<std::vector<float>> first;
  for (int r = 0; r < 2; ++r) {
    g.run();
    std::vector<std::vector<float>> now = {ctx().download<float>(y.buffer()), ctx().download<float>(dx.buffer()),
                                           ctx().download<float>(dw.buffer())};
    if (r == 0) first = now;
    for (std::size_t i = 0; i < now.size(); ++i)
      EXPECT_EQ(std::memcmp(now[i].data(), first[i].data(), now[i].size() * 4), 0) << i;
  }
}

}  // namespace
}  // namespace ptn::test
