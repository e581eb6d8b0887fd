// concat at the pre-training sizes: [32, 1024] and [32, 512] -> [32, 1536], and back.
#include "bench_util.h"
#include "nn/concat.h"

namespace {

constexpr std::uint32_t kBatch = 32, kA = 1024, kC = 512;

void BM_concat_forward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor x1(ctx, {kBatch, kA}, "x1"), x2(ctx, {kBatch, kC}, "x2"), y(ctx, {kBatch, kA + kC}, "y");
  ctx.upload(x1.buffer(), std::vector<float>(x1.numel(), 0.25f));
  ctx.upload(x2.buffer(), std::vector<float>(x2.numel(), 0.5f));
  rt::Graph graph(ctx);
  nn::concat_forward(graph, x1, x2, y);
  bench::run_timed(state, graph);
}

void BM_concat_backward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor dy(ctx, {kBatch, kA + kC}, "dy"), dx1(ctx, {kBatch, kA}, "dx1"), dx2(ctx, {kBatch, kC}, "dx2");
  ctx.upload(dy.buffer(), std::vector<float>(dy.numel(), 0.25f));
  ctx.upload(dx2.buffer(), std::vector<float>(dx2.numel(), 0.0f));
  rt::Graph graph(ctx);
  nn::concat_backward(graph, dy, dx1, dx2, false, state.range(0) != 0);
  bench::run_timed(state, graph);
}

BENCHMARK(BM_concat_forward)->Apply(ptn::bench::repeated);
// Arg: 1 accumulates into dx2 (the rotated code's gradient, summed over the unrolled steps).
BENCHMARK(BM_concat_backward)->Arg(0)->Arg(1)->Apply(ptn::bench::repeated);

}  // namespace
