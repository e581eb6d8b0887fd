// linear forward and backward against the double-precision reference, for both
// GEMM variants, at the paper's skinny shapes and odd ones; finite differences. The
// weight gradient of batches up to 16 with IN a multiple of 4 runs the rank-update shader
// linear_backward_weight (in parts of 8 batch entries), other shapes the GEMM.
#include "nn/linear.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

class LinearTest : public VkTest {
 protected:
  void check_case(nn::Shape xs, nn::Shape ws, nn::Activation a, nn::GemmVariant variant) {
    SCOPED_TRACE("x " + nn::to_string(xs) + " w " + nn::to_string(ws));
    const nn::LinearParams p{a, variant};
    const nn::Shape ys{xs[0], ws[0]};
    const auto x = random_floats(nn::numel(xs), 1), w = random_floats(nn::numel(ws), 2, -0.05f, 0.05f);
    const auto b = random_floats(ws[0], 3), dy = random_floats(nn::numel(ys), 4);
    nn::Tensor tx(ctx(), xs, "x"), tw(ctx(), ws, "w"), tb(ctx(), {ws[0]}, "b"), ty(ctx(), ys, "y");
    nn::Tensor tdy(ctx(), ys, "dy"), tdx(ctx(), xs, "dx"), tdw(ctx(), ws, "dw"), tdb(ctx(), {ws[0]}, "db");
    ctx().upload(tx.buffer(), x);
    ctx().upload(tw.buffer(), w);
    ctx().upload(tb.buffer(), b);
    ctx().upload(tdy.buffer(), dy);
    rt::Graph g(ctx());
    nn::linear_forward(g, tx, tw, tb, ty, p);
    nn::linear_backward_data(g, tdy, tw, tdx, p);
    nn::linear_backward_weight(g, tx, tdy, tdw, tdb, p);
    g.run();
    // fp32 sums of up to 16384 products: relative L2 error below 1e-5.
    const double tol = 1e-5;
    EXPECT_LT(rel_l2(ctx().download<float>(ty.buffer()),
                     nn::linear_forward_reference(to_double(x), xs, to_double(w), ws, to_double(b), a)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdx.buffer()),
                     nn::linear_backward_data_reference(to_double(dy), xs, to_double(w), ws)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdw.buffer()),
                     nn::linear_backward_weight_reference(to_double(x), xs, to_double(dy), ws)),
              tol);
    EXPECT_LT(rel_l2(ctx().download<float>(tdb.buffer()), channel_sums(dy, ws[0], 1)), tol);
  }

  void check_all(nn::GemmVariant v) {
    using A = nn::Activation;
    check_case({6, 16384}, {1024, 16384}, A::Relu, v);  // fc1
    check_case({6, 1024}, {1024, 1024}, A::Relu, v);    // fc2
    check_case({6, 512}, {13824, 512}, A::Relu, v);     // decoder fc
    check_case({1, 7}, {3, 7}, A::None, v);
    check_case({9, 33}, {65, 33}, A::Tanh, v);
    check_case({13, 100}, {129, 100}, A::Sigmoid, v);  // rank update in two parts, partial runs and rows
    check_case({16, 1028}, {3, 1028}, A::None, v);     // two full parts, fewer rows than one invocation's
    check_case({17, 64}, {20, 64}, A::None, v);        // batch 17: the GEMM
  }

  // dW += dy^T x on a dW that holds values already.
  void check_accumulate(std::uint32_t batch, nn::GemmVariant v) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    const nn::Shape xs{batch, 40}, ws{24, 40}, ys{batch, 24};
    const auto x = random_floats(nn::numel(xs), 1), dy = random_floats(nn::numel(ys), 2);
    const auto before = random_floats(nn::numel(ws), 3), bias_before = random_floats(24, 4);
    nn::Tensor tx(ctx(), xs, "x"), tdy(ctx(), ys, "dy"), tdw(ctx(), ws, "dw"), tdb(ctx(), {24}, "db");
    ctx().upload(tx.buffer(), x);
    ctx().upload(tdy.buffer(), dy);
    ctx().upload(tdw.buffer(), before);
    ctx().upload(tdb.buffer(), bias_before);
    rt::Graph g(ctx());
    nn::linear_backward_weight(g, tx, tdy, tdw, tdb, {nn::Activation::None, v}, true);
    g.run();
    auto want = nn::linear_backward_weight_reference(to_double(x), xs, to_double(dy), ws);
    for (std::size_t i = 0; i < want.size(); ++i) want[i] += before[i];
    auto want_bias = channel_sums(dy, 24, 1);
    for (std::size_t i = 0; i < want_bias.size(); ++i) want_bias[i] += bias_before[i];
    EXPECT_LT(rel_l2(ctx().download<float>(tdw.buffer()), want), 1e-5);
    EXPECT_LT(rel_l2(ctx().download<float>(tdb.buffer()), want_bias), 1e-5);
  }
  void check_accumulate_all(nn::GemmVariant v) {
    for (std::uint32_t batch : {6u, 13u, 20u}) check_accumulate(batch, v);  // rank update, in two parts, GEMM
    // dx += dy W, where an input feeds two layers.
    const nn::Shape xs{5, 36}, ws{20, 36}, ys{5, 20};
    const auto w = random_floats(nn::numel(ws), 5), dy = random_floats(nn::numel(ys), 6);
    const auto before = random_floats(nn::numel(xs), 7);
    nn::Tensor tw(ctx(), ws, "w"), tdy(ctx(), ys, "dy"), tdx(ctx(), xs, "dx");
    ctx().upload(tw.buffer(), w);
    ctx().upload(tdy.buffer(), dy);
    ctx().upload(tdx.buffer(), before);
    rt::Graph g(ctx());
    nn::linear_backward_data(g, tdy, tw, tdx, {nn::Activation::None, v}, true);
    g.run();
    auto want = nn::linear_backward_data_reference(to_double(dy), xs, to_double(w), ws);
    for (std::size_t i = 0; i < want.size(); ++i) want[i] += before[i];
    EXPECT_LT(rel_l2(ctx().download<float>(tdx.buffer()), want), 1e-5) << "backward data";
  }
};

TEST_F(LinearTest, MatchesReferenceWithLanes) { check_all(nn::GemmVariant::Lanes); }
TEST_F(LinearTest, MatchesReferenceWithTiled) { check_all(nn::GemmVariant::Tiled); }
TEST_F(LinearTest, GradientsAccumulateWithLanes) { check_accumulate_all(nn::GemmVariant::Lanes); }
TEST_F(LinearTest, GradientsAccumulateWithTiled) { check_accumulate_all(nn::GemmVariant::Tiled); }
TEST_F(LinearTest, MatchesReferenceWithColumns) { check_all(nn::GemmVariant::Columns); }
TEST_F(LinearTest, GradientsAccumulateWithColumns) { check_accumulate_all(nn::GemmVariant::Columns); }
// The lanes variant where inputs cannot be texel buffers: the storage-buffer build.
TEST_F(LinearTest, MatchesReferenceWithLanesFromStorageBuffers) {
  lower_limits("texel_buffer_elements=1");
  check_all(nn::GemmVariant::Lanes);
}

TEST(LinearReference, BackwardMatchesFiniteDifferences) {
  const nn::Shape xs{3, 5}, ws{4, 5};
  auto x = to_double(random_floats(15, 5)), w = to_double(random_floats(20, 6));
  const auto r = to_double(random_floats(12, 7));
  auto loss = [&] { return dot(r, nn::linear_forward_reference(x, xs, w, ws, {}, nn::Activation::None)); };
  const auto dx = nn::linear_backward_data_reference(r, xs, w, ws);
  const auto dw = nn::linear_backward_weight_reference(x, xs, r, ws);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(central_difference(loss, x, i), dx[i], 1e-8) << i;
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(central_difference(loss, w, i), dw[i], 1e-8) << i;
}

TEST_F(VkTest, LinearRepeatedRunsAreBitIdentical) {
  const nn::Shape xs{6, 300}, ws{70, 300};
  nn::Tensor x(ctx(), xs, "x"), w(ctx(), ws, "w"), b(ctx(), {70}, "b"), y(ctx(), {6, 70}, "y");
  nn::Tensor dx(ctx(), xs, "dx"), dw(ctx(), ws, "dw"), db(ctx(), {70}, "db");
  ctx().upload(x.buffer(), random_floats(nn::numel(xs), 1));
  ctx().upload(w.buffer(), random_floats(nn::numel(ws), 2));
  ctx().upload(b.buffer(), random_floats(70, 3));
  rt::Graph g(ctx());
  nn::linear_forward(g, x, w, b, y, {nn::Activation::Relu});
  nn::linear_backward_data(g, y, w, dx);
  nn::linear_backward_weight(g, x, y, dw, db);
  std::vector<std::vector<float>> first;
  for (int r = 0; r < 3; ++r) {
    g.run();
    const std::vector<std::vector<float>> now = {ctx().download<float>(y.buffer()), ctx().download<float>(dx.buffer()),
                                                 ctx().download<float>(dw.buffer()),
                                                 ctx().download<float>(db.buffer())};
    if (r == 0) first = now;
    EXPECT_EQ(now, first) << "replay " << r;  // float == on identical bits; no NaNs here
  }
}

TEST_F(VkTest, LinearRejectsMismatchedShapes) {
  nn::Tensor x(ctx(), {2, 8}, "x"), w(ctx(), {4, 7}, "w"), y(ctx(), {2, 4}, "y");
  rt::Graph g(ctx());
  EXPECT_NE(error_of([&] { nn::linear_forward(g, x, w, {}, y); }).find("x has 8 features, weight expects 7"),
            std::string::npos);
}

}  // namespace
}  // namespace ptn::test
