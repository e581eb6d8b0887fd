// linear forward, backward-data and backward-weight at the paper's fully connected layers, batch 6.
#include "bench_util.h"
#include "nn/linear.h"

namespace {

using namespace ptn;

struct Layer {
  const char* name;
  std::uint32_t in, out;
};
const Layer kLayers[] = {
    {"fc1", 16384, 1024}, {"fc2", 1024, 1024}, {"identity", 1024, 512}, {"decoder_fc", 512, 13824}};

enum Direction { kForward, kBackwardData, kBackwardWeight };

void BM_linear(benchmark::State& state, Direction dir) {
  rt::Context& ctx = bench::context();
  const Layer& l = kLayers[state.range(0)];
  state.SetLabel(l.name);
  nn::Tensor x(ctx, {6, l.in}, "x"), w(ctx, {l.out, l.in}, "w"), b(ctx, {l.out}, "b"), y(ctx, {6, l.out}, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.5f));
  ctx.upload(w.buffer(), std::vector<float>(w.numel(), 0.01f));
  rt::Graph g(ctx);
  const nn::LinearParams p{nn::Activation::Relu};
  if (dir == kForward) nn::linear_forward(g, x, w, b, y, p);
  if (dir == kBackwardData) nn::linear_backward_data(g, y, w, x, p);
  if (dir == kBackwardWeight) nn::linear_backward_weight(g, x, y, w, b, p);
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_linear, forward, kForward)->DenseRange(0, 3)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_linear, backward_data, kBackwardData)->DenseRange(0, 3)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_linear, backward_weight, kBackwardWeight)->DenseRange(0, 3)->Apply(bench::repeated);

}  // namespace
