// fill over a decoder-activation-sized tensor [6, 96, 15, 15, 15].
#include "bench_util.h"
#include "nn/fill.h"
#include "nn/tensor.h"

namespace {

void BM_fill(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor y(ctx, {6, 96, 15, 15, 15}, "y");
  rt::Graph graph(ctx);
  nn::fill(graph, y.buffer(), static_cast<std::uint32_t>(y.numel()), 0.5f);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_fill)->Apply(ptn::bench::repeated);

}  // namespace
