// channels_last at the copies conv_weight_grad makes on CPU devices: the x of deconv1
// [6, 512, 27] and of deconv3 [6, 96, 3375] (paper size, batch 6).
#include "bench_util.h"
#include "nn/channels_last.h"
#include "nn/tensor.h"

namespace {

void BM_channels_last(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const auto c = static_cast<std::uint32_t>(state.range(0)), s = static_cast<std::uint32_t>(state.range(1));
  nn::Tensor x(ctx, {6, c, s}, "x"), y(ctx, {6, s, c}, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.25f));
  rt::Graph graph(ctx);
  nn::channels_last(graph, 6, c, s, x.view().view, y.view().view);
  bench::run_timed(state, graph);
}

// Args: channels, positions.
BENCHMARK(BM_channels_last)->Args({512, 27})->Args({96, 3375})->Apply(ptn::bench::repeated);

}  // namespace
