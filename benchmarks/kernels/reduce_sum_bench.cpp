// reduce_sum over a 32^3 x 144 silhouette-sized array: the loss reduction of a training step.
#include "bench_util.h"
#include "nn/reduce_sum.h"

namespace {

void BM_reduce_sum(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const auto n = static_cast<std::uint32_t>(state.range(0));
  rt::Buffer x = ctx.buffer(n * 4ull, rt::MemoryKind::Device, "x"), sum = ctx.buffer(4, rt::MemoryKind::Device, "sum");
  rt::Buffer scratch = ctx.buffer(nn::reduce_sum_scratch_bytes(ctx, n), rt::MemoryKind::Device, "scratch");
  ctx.upload(x, std::vector<float>(n, 1.0f));
  rt::Graph graph(ctx);
  nn::reduce_sum(graph, x, n, scratch, sum);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_reduce_sum)->Arg(6 * 24 * 32 * 32)->Arg(6 * 32 * 32 * 32)->Apply(ptn::bench::repeated);

}  // namespace
