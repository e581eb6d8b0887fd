// scale in place over a decoder-activation-sized tensor [6, 96, 15, 15, 15].
#include "bench_util.h"
#include "nn/scale.h"

namespace {

void BM_scale(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor x(ctx, {6, 96, 15, 15, 15}, "x");
  ctx.upload(x.view().view, std::vector<float>(x.numel(), 1.0f));
  rt::Graph graph(ctx);
  nn::scale(graph, x, x, 0.5f);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_scale)->Apply(ptn::bench::repeated);

}  // namespace
