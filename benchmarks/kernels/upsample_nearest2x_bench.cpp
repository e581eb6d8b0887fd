// upsample_nearest2x at the pre-training image decoder's upsamplings (batch 32, f_dim 64):
// [32, 256, 8, 8] -> [32, 256, 16, 16] and [32, 128, 16, 16] -> [32, 128, 32, 32].
#include "bench_util.h"
#include "nn/upsample_nearest2x.h"

namespace {

ptn::nn::Shape input_shape(const benchmark::State& state) {
  const auto c = static_cast<std::uint32_t>(state.range(0)), h = static_cast<std::uint32_t>(state.range(1));
  return {32, c, h, h};
}

void BM_upsample_nearest2x_forward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s = input_shape(state);
  nn::Tensor x(ctx, s, "x"), y(ctx, nn::upsample_nearest2x_shape(s), "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.25f));
  rt::Graph graph(ctx);
  nn::upsample_nearest2x_forward(graph, x, y);
  bench::run_timed(state, graph);
}

void BM_upsample_nearest2x_backward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s = input_shape(state);
  nn::Tensor dy(ctx, nn::upsample_nearest2x_shape(s), "dy"), dx(ctx, s, "dx");
  ctx.upload(dy.buffer(), std::vector<float>(dy.numel(), 0.25f));
  ctx.upload(dx.buffer(), std::vector<float>(dx.numel(), 0.0f));
  rt::Graph graph(ctx);
  nn::upsample_nearest2x_backward(graph, dy, dx, state.range(2) != 0);
  bench::run_timed(state, graph);
}

// Args: channels, input height (= width); the backward's third, 1: accumulate into dx.
BENCHMARK(BM_upsample_nearest2x_forward)->Args({256, 8})->Args({128, 16})->Apply(ptn::bench::repeated);
BENCHMARK(BM_upsample_nearest2x_backward)
    ->Args({256, 8, 0})
    ->Args({128, 16, 0})
    ->Args({128, 16, 1})
    ->Apply(ptn::bench::repeated);

}  // namespace
