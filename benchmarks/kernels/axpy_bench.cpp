// axpy over a decoder-activation-sized tensor [6, 96, 15, 15, 15].
#include "bench_util.h"
#include "nn/axpy.h"
#include "nn/tensor.h"

namespace {

void BM_axpy(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor x(ctx, {6, 96, 15, 15, 15}, "x"), y(ctx, {6, 96, 15, 15, 15}, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 1.0f));
  ctx.upload(y.buffer(), std::vector<float>(y.numel(), 1.0f));
  rt::Graph graph(ctx);
  nn::axpy(graph, 0.5f, x.buffer(), y.buffer(), static_cast<std::uint32_t>(x.numel()));
  bench::run_timed(state, graph);
}
BENCHMARK(BM_axpy)->Apply(ptn::bench::repeated);

}  // namespace
