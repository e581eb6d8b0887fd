// bilinear forward (relu) and backward at the rotator's Bilinear(512, 3 -> 512), batch 32
// (RNN-1, 2) and 2 (RNN-16). The backward is a later unrolled step's: dx1 (dh), dweight and
// dbias accumulated, no dx2 (the action is an input).
#include "bench_util.h"
#include "nn/bilinear.h"

namespace {

using namespace ptn;

void BM_bilinear(benchmark::State& state, bool backward) {
  rt::Context& ctx = bench::context();
  const auto batch = static_cast<std::uint32_t>(state.range(0));
  const std::uint32_t I = 512, J = 3, O = 512;
  nn::Tensor x1(ctx, {batch, I}, "h"), x2(ctx, {batch, J}, "a"), w(ctx, {O, I, J}, "w"), b(ctx, {O}, "b");
  nn::Tensor y(ctx, {batch, O}, "y"), dx1(ctx, {batch, I}, "dh"), dw(ctx, {O, I, J}, "dw"), db(ctx, {O}, "db");
  ctx.upload(x1.buffer(), std::vector<float>(x1.numel(), 0.5f));
  ctx.upload(x2.buffer(), std::vector<float>(x2.numel(), 1.0f));
  ctx.upload(w.buffer(), std::vector<float>(w.numel(), 0.01f));
  ctx.upload(y.buffer(), std::vector<float>(y.numel(), 0.1f));  // the backward's dy
  rt::Graph g(ctx);
  if (backward)
    nn::bilinear_backward(g, x1, x2, w, y, {.dx1 = dx1, .dweight = dw, .dbias = db, .accumulate_weight = true});
  else
    nn::bilinear_forward(g, x1, x2, w, b, y, {nn::Activation::Relu});
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_bilinear, forward, false)->Arg(32)->Arg(2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_bilinear, backward, true)->Arg(32)->Arg(2)->Apply(bench::repeated);

}  // namespace
