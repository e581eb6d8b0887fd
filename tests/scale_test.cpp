// scale out of place and in place against the reference (bit-exact: one fp32
// multiply), and the overlap and shape errors.
#include "nn/scale.h"
#include "vk_test.h"

namespace ptn::test {
namespace {

TEST_F(VkTest, ScaleMatchesTheReferenceOutOfPlaceAndInPlace) {
  for (const nn::Shape& s : std::vector<nn::Shape>{{1}, {63}, {2, 65}, {6, 96, 7, 7, 7}}) {
    SCOPED_TRACE(nn::to_string(s));
    const auto xs = random_floats(nn::numel(s), 1);
    nn::Tensor x(ctx(), s, "x"), y(ctx(), s, "y");
    ctx().upload(x.buffer(), xs);
    rt::Graph g(ctx());
    nn::scale(g, x, y, -0.75f);
    nn::scale(g, x, x, 3.0f);
    g.run();
    std::vector<float> want(xs.size()), in_place = xs;
    nn::scale_reference(-0.75f, xs, want);
    nn::scale_reference(3.0f, in_place, in_place);
    EXPECT_EQ(ctx().download<float>(y.buffer()), want);  // one fp32 multiply each: bit-exact
    EXPECT_EQ(ctx().download<float>(x.buffer()), in_place);
  }
}

TEST_F(VkTest, ScaleRejectsPartialOverlapAndWrongShapes) {
  nn::Tensor big(ctx(), {64}, "big"), a(ctx(), {16}, "a"), b(ctx(), {4, 4}, "b");
  const nn::TensorView lo{big.buffer().view(0, 64), {16}}, hi{big.buffer().view(32, 64), {16}};
  rt::Graph g(ctx());
  EXPECT_EQ(error_of([&] { nn::scale(g, lo, hi, 2.0f); }),
            "scale: x and y overlap without being the same view; pass one view for in place");
  EXPECT_EQ(error_of([&] { nn::scale(g, a, b, 2.0f); }), "scale: y has shape [4, 4], expected [16]");
  EXPECT_NO_THROW(nn::scale(g, lo, nn::TensorView{big.buffer().view(64, 64), {16}}, 2.0f));
}

}  // namespace
}  // namespace ptn::test
