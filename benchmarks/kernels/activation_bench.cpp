// Standalone activations at the decoder's deconv2 output, [6, 96, 15, 15, 15].
#include "bench_util.h"
#include "nn/activation.h"

namespace {

const ptn::nn::Shape kShape{6, 96, 15, 15, 15};

void BM_activation_forward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor x(ctx, kShape, "x"), y(ctx, kShape, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.25f));
  rt::Graph graph(ctx);
  nn::activation_forward(graph, static_cast<nn::Activation>(state.range(0)), x, y);
  bench::run_timed(state, graph);
}

void BM_activation_backward(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  nn::Tensor y(ctx, kShape, "y"), dy(ctx, kShape, "dy"), dx(ctx, kShape, "dx");
  ctx.upload(y.buffer(), std::vector<float>(y.numel(), 0.25f));
  ctx.upload(dy.buffer(), std::vector<float>(y.numel(), 1.0f));
  rt::Graph graph(ctx);
  nn::activation_backward(graph, static_cast<nn::Activation>(state.range(0)), y, dy, dx);
  bench::run_timed(state, graph);
}

// Args: nn::Activation values 1 relu, 2 sigmoid, 3 tanh.
BENCHMARK(BM_activation_forward)->DenseRange(1, 3)->Apply(ptn::bench::repeated);
BENCHMARK(BM_activation_backward)->DenseRange(1, 3)->Apply(ptn::bench::repeated);

}  // namespace
