// outer_product forward (bit-exact: one fp32 multiply per float) and backward against
// the double-precision reference, at odd sizes, wide rows and the rotator's; accumulate
// and optional gradients; shape, overlap and device-limit errors.
#include "nn/outer_product.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct Case {
  std::uint32_t batch, rows, cols;  // B, I, J
};
// One float; odd sizes; rows and columns past a workgroup; the rotator at batch 32 and 2.
const Case kCases[] = {{1, 1, 1}, {3, 5, 3}, {2, 70, 130}, {32, 512, 3}, {2, 512, 3}};

std::string name(const Case& c) {
  return "B " + std::to_string(c.batch) + " I " + std::to_string(c.rows) + " J " + std::to_string(c.cols);
}

class OuterProductTest : public VkTest {
 protected:
  // Runs the backward with dx1 and dx2 holding `before1` / `before2` (empty: not wanted).
  nn::OuterProductReferenceGrads backward(const Case& c, const std::vector<float>& x1, const std::vector<float>& x2,
                                          const std::vector<float>& dz, const std::vector<float>& before1,
                                          const std::vector<float>& before2, nn::OuterProductAccumulate acc,
                                          std::size_t* launches = nullptr) {
    const nn::Shape s1{c.batch, c.rows}, s2{c.batch, c.cols};
    nn::Tensor t1 = upload(s1, x1, "x1"), t2 = upload(s2, x2, "x2"), tdz = upload({c.batch, c.rows * c.cols}, dz, "dz");
    nn::Tensor d1, d2;
    if (!before1.empty()) d1 = upload(s1, before1, "dx1");
    if (!before2.empty()) d2 = upload(s2, before2, "dx2");
    rt::Graph g(ctx());
    nn::outer_product_backward(g, tdz, t1, t2, before1.empty() ? nn::TensorView{} : d1.view(),
                               before2.empty() ? nn::TensorView{} : d2.view(), acc);
    if (launches) *launches = g.node_count();
    g.run();
    nn::OuterProductReferenceGrads got;
    if (!before1.empty()) got.dx1 = to_double(ctx().download<float>(d1.buffer()));
    if (!before2.empty()) got.dx2 = to_double(ctx().download<float>(d2.buffer()));
    return got;
  }
};

TEST_F(OuterProductTest, ForwardMatchesTheReferenceBitForBit) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const auto x1 = random_floats(c.batch * c.rows, 1), x2 = random_floats(c.batch * c.cols, 2);
    nn::Tensor t1 = upload({c.batch, c.rows}, x1, "x1"), t2 = upload({c.batch, c.cols}, x2, "x2");
    nn::Tensor z(ctx(), {c.batch, c.rows * c.cols}, "z");
    rt::Graph g(ctx());
    nn::outer_product_forward(g, t1, t2, z);
    g.run();
    // The double product of two floats is exact, so rounding it once gives the fp32 product.
    const auto want = nn::outer_product_forward_reference(to_double(x1), to_double(x2), c.batch);
    EXPECT_EQ(ctx().download<float>(z.buffer()), std::vector<float>(want.begin(), want.end()));
  }
}

TEST_F(OuterProductTest, BackwardMatchesTheReference) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const auto x1 = random_floats(c.batch * c.rows, 3), x2 = random_floats(c.batch * c.cols, 4);
    const auto dz = random_floats(std::size_t{c.batch} * c.rows * c.cols, 5);
    const std::vector<float> nan1(x1.size(), NAN), nan2(x2.size(), NAN);  // overwritten
    const auto got = backward(c, x1, x2, dz, nan1, nan2, {});
    const auto want = nn::outer_product_backward_reference(to_double(dz), to_double(x1), to_double(x2), c.batch);
    // fp32 sums of up to 512 products in order: relative L2 error below 1e-6.
    EXPECT_LT(rel_l2(std::vector<float>(got.dx1.begin(), got.dx1.end()), want.dx1), 1e-6);
    EXPECT_LT(rel_l2(std::vector<float>(got.dx2.begin(), got.dx2.end()), want.dx2), 1e-6);
  }
}

// Each gradient adds to what it holds, or overwrites it, by its own flag.
TEST_F(OuterProductTest, BackwardAccumulatesEachGradientByItsOwnFlag) {
  const Case c{3, 5, 3};
  const auto x1 = random_floats(15, 6), x2 = random_floats(9, 7), dz = random_floats(45, 8);
  const auto before1 = random_floats(15, 9), before2 = random_floats(9, 10);
  const auto want = nn::outer_product_backward_reference(to_double(dz), to_double(x1), to_double(x2), c.batch);
  for (const nn::OuterProductAccumulate acc : {nn::OuterProductAccumulate{true, false}, {false, true}, {true, true}}) {
    SCOPED_TRACE(std::string("accumulate dx1 ") + (acc.dx1 ? "yes" : "no") + ", dx2 " + (acc.dx2 ? "yes" : "no"));
    const auto got = backward(c, x1, x2, dz, before1, before2, acc);
    auto want1 = want.dx1, want2 = want.dx2;
    for (std::size_t i = 0; i < want1.size(); ++i) want1[i] += acc.dx1 ? before1[i] : 0.0;
    for (std::size_t i = 0; i < want2.size(); ++i) want2[i] += acc.dx2 ? before2[i] : 0.0;
    EXPECT_LT(rel_l2(std::vector<float>(got.dx1.begin(), got.dx1.end()), want1), 1e-6);
    EXPECT_LT(rel_l2(std::vector<float>(got.dx2.begin(), got.dx2.end()), want2), 1e-6);
  }
}

// An empty view is a gradient not wanted: one launch for the other.
TEST_F(OuterProductTest, BackwardLaunchesOnlyTheWantedGradients) {
  const Case c{2, 70, 130};
  const auto x1 = random_floats(140, 11), x2 = random_floats(260, 12), dz = random_floats(2 * 70 * 130, 13);
  const auto want = nn::outer_product_backward_reference(to_double(dz), to_double(x1), to_double(x2), c.batch);
  std::size_t launches = 0;
  const auto only1 = backward(c, x1, x2, dz, std::vector<float>(140, 0.0f), {}, {}, &launches);
  EXPECT_EQ(launches, 1u);
  EXPECT_LT(rel_l2(std::vector<float>(only1.dx1.begin(), only1.dx1.end()), want.dx1), 1e-6);
  const auto only2 = backward(c, x1, x2, dz, {}, std::vector<float>(260, 0.0f), {}, &launches);
  EXPECT_EQ(launches, 1u);
  EXPECT_LT(rel_l2(std::vector<float>(only2.dx2.begin(), only2.dx2.end()), want.dx2), 1e-6);
}

TEST_F(VkTest, OuterProductRejectsBadShapesAndOverlaps) {
  nn::Tensor x1(ctx(), {3, 5}, "x1"), x2(ctx(), {3, 3}, "x2"), z(ctx(), {3, 15}, "z"), bad(ctx(), {2, 3}, "bad");
  nn::Tensor dx1(ctx(), {3, 5}, "dx1"), big(ctx(), {64}, "big");
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::outer_product_forward(g, x1, bad, z); }),
            "outer_product_forward: x1 and x2 must be [B, I] and [B, J] with B, I, J > 0, got [3, 5] and [2, 3]");
  EXPECT_EQ(error_of([&] { nn::outer_product_forward(g, x1, x2, dx1); }),
            "outer_product_forward: z has shape [3, 5], expected [3, 15]");
  const nn::TensorView z_on_x1{big.buffer().view(0, 256), {3, 15}}, x1_in_big{big.buffer().view(160, 60), {3, 5}};
  EXPECT_EQ(error_of([&] { nn::outer_product_forward(g, x1_in_big, x2, z_on_x1); }),
            "outer_product_forward: z and x1 overlap");
  EXPECT_EQ(error_of([&] { nn::outer_product_backward(g, z, x1, x2, x2, {}); }),
            "outer_product_backward: dx1 has shape [3, 3], expected [3, 5]");
  EXPECT_EQ(error_of([&] { nn::outer_product_backward(g, z, x1, x2, dx1, dx1); }),
            "outer_product_backward: dx2 has shape [3, 5], expected [3, 3]");
  EXPECT_EQ(error_of([&] { nn::outer_product_backward(g, z, x1, x2, {}, x2); }),
            "outer_product_backward: dx2 and x2 overlap");
  EXPECT_EQ(error_of([&] { nn::outer_product_backward(g, z_on_x1, x1, x2, x1_in_big, {}); }),
            "outer_product_backward: dx1 and dz overlap");
  EXPECT_EQ(g.node_count(), 0u);
}

// dx2 of I = 200 loops 200 times an invocation; a batch of 4 needs 4 workgroup rows.
TEST(OuterProductLimits, RejectsLoopsAndWorkgroupCountsBeyondTheDevice) {
  rt::Context loops(lowered("loop_iterations=100"));
  nn::Tensor x1(loops, {2, 200}, "x1"), x2(loops, {2, 3}, "x2"), dz(loops, {2, 600}, "dz"), dx2(loops, {2, 3}, "dx2");
  rt::Graph g(loops);
  EXPECT_EQ(error_of([&] { nn::outer_product_backward(g, dz, x1, x2, {}, dx2); }),
            "outer_product_backward dx2: an invocation would loop 200 times over I, more than the device's 100 "
            "(lavapipe ends longer loops)");
  EXPECT_NO_THROW(nn::outer_product_forward(g, x1, x2, dz));  // J = 3 iterations
  rt::Context groups(lowered("workgroup_count=3"));
  nn::Tensor y1(groups, {4, 5}, "x1"), y2(groups, {4, 3}, "x2"), z(groups, {4, 15}, "z");
  rt::Graph h(groups);
  EXPECT_EQ(error_of([&] { nn::outer_product_forward(h, y1, y2, z); }),
            "outer_product_forward: needs 1 x 4 workgroups, more than the device's 3 x 3 (maxComputeWorkGroupCount); "
            "use a smaller batch");
  EXPECT_TRUE(loops.instance().take_validation_messages().empty());
  EXPECT_TRUE(groups.instance().take_validation_messages().empty());
}

}  // namespace
}  // namespace ptn::test
