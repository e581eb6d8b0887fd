// The losses of one paper-sized training step: projections P = [6, 24, 32, 32]
// against 24 stored views, and the volume [6, 1, 32, 32, 32]; kernel and reduce_sum.
#include <numeric>

#include "bench_util.h"
#include "nn/losses.h"

namespace {

void BM_projection_loss(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s{6, 24, 32, 32};
  nn::Tensor p(ctx, s, "pred"), masks(ctx, s, "masks"), grad(ctx, s, "grad");
  ctx.upload(p.buffer(), std::vector<float>(p.numel(), 0.5f));
  ctx.upload(masks.buffer(), std::vector<float>(p.numel(), 1.0f));
  std::vector<std::uint32_t> all(24);
  std::iota(all.begin(), all.end(), 0u);
  rt::Buffer views = ctx.buffer(all.size() * 4, rt::MemoryKind::Device, "views");
  rt::Buffer loss = ctx.buffer(4, rt::MemoryKind::Device, "loss");
  ctx.upload(views, all);
  rt::Graph graph(ctx);
  nn::projection_loss(graph, p, masks, views, grad, loss);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_projection_loss)->Apply(ptn::bench::repeated);

void BM_volume_loss(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s{6, 1, 32, 32, 32};
  nn::Tensor p(ctx, s, "pred"), target(ctx, s, "target"), grad(ctx, s, "grad");
  ctx.upload(p.buffer(), std::vector<float>(p.numel(), 0.5f));
  ctx.upload(target.buffer(), std::vector<float>(p.numel(), 1.0f));
  rt::Buffer loss = ctx.buffer(4, rt::MemoryKind::Device, "loss");
  rt::Graph graph(ctx);
  nn::volume_loss(graph, p, target, grad, loss, {.accumulate = state.range(0) != 0});
  bench::run_timed(state, graph);
}
// Arg: 1 accumulates into the gradient (PTN-Comb).
BENCHMARK(BM_volume_loss)->Arg(0)->Arg(1)->Apply(ptn::bench::repeated);

}  // namespace
