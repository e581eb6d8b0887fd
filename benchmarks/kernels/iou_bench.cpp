// IoU of a batch of predicted volumes, [6, 32, 32, 32].
#include "bench_util.h"
#include "nn/iou.h"

namespace {

void BM_iou(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s{6, 32, 32, 32};
  nn::Tensor p(ctx, s, "pred"), truth(ctx, s, "truth"), out(ctx, {6}, "iou");
  rt::Buffer counts = ctx.buffer(6 * 8, rt::MemoryKind::Device, "counts");
  std::vector<float> half(p.numel());
  for (std::size_t i = 0; i < half.size(); ++i) half[i] = (i % 3) ? 0.7f : 0.2f;
  ctx.upload(p.buffer(), half);
  ctx.upload(truth.buffer(), std::vector<float>(p.numel(), 1.0f));
  rt::Graph graph(ctx);
  nn::iou(graph, p, truth, out, counts);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_iou)->Apply(ptn::bench::repeated);

}  // namespace
