// outer_product forward and backward (dx1 and dx2) at the rotator's sizes: I = 512, J = 3,
// batch 32 (RNN-1, 2) and 2 (RNN-16).
#include "bench_util.h"
#include "nn/outer_product.h"

namespace {

using namespace ptn;

void BM_outer_product(benchmark::State& state, bool backward) {
  rt::Context& ctx = bench::context();
  const auto batch = static_cast<std::uint32_t>(state.range(0));
  const std::uint32_t I = 512, J = 3;
  nn::Tensor x1(ctx, {batch, I}, "x1"), x2(ctx, {batch, J}, "x2"), z(ctx, {batch, I * J}, "z");
  nn::Tensor dx1(ctx, {batch, I}, "dx1"), dx2(ctx, {batch, J}, "dx2");
  ctx.upload(x1.buffer(), std::vector<float>(x1.numel(), 0.5f));
  ctx.upload(x2.buffer(), std::vector<float>(x2.numel(), 0.25f));
  ctx.upload(z.buffer(), std::vector<float>(z.numel(), 0.1f));  // the backward's dz
  rt::Graph g(ctx);
  if (backward)
    nn::outer_product_backward(g, z, x1, x2, dx1, dx2);
  else
    nn::outer_product_forward(g, x1, x2, z);
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_outer_product, forward, false)->Arg(32)->Arg(2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_outer_product, backward, true)->Arg(32)->Arg(2)->Apply(bench::repeated);

}  // namespace
