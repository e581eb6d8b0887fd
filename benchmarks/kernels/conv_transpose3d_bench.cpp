// conv_transpose3d forward, backward-data and backward-weight at the paper's decoder layers, batch 6.
#include "bench_util.h"
#include "nn/conv_transpose3d.h"

namespace {

using namespace ptn;

struct Layer {
  const char* name;
  nn::Shape x, w;
  std::uint32_t stride, pad;
};
const Layer kLayers[] = {{"deconv1", {6, 512, 3, 3, 3}, {512, 256, 4, 4, 4}, 1, 0},
                         {"deconv2", {6, 256, 6, 6, 6}, {256, 96, 5, 5, 5}, 2, 0},
                         {"deconv3", {6, 96, 15, 15, 15}, {96, 1, 6, 6, 6}, 2, 1}};

enum Direction { kForward, kBackwardData, kBackwardWeight };

void BM_conv_transpose3d(benchmark::State& state, Direction dir) {
  rt::Context& ctx = bench::context();
  const Layer& l = kLayers[state.range(0)];
  state.SetLabel(l.name);
  nn::ConvTranspose3dParams p;
  p.stride = {l.stride, l.stride, l.stride};
  p.padding = {l.pad, l.pad, l.pad};
  p.activation = nn::Activation::Relu;
  const nn::Shape ys = nn::conv_transpose3d_output_shape(l.x, l.w, p);
  nn::Tensor x(ctx, l.x, "x"), w(ctx, l.w, "w"), b(ctx, {l.w[1]}, "b"), y(ctx, ys, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.5f));
  ctx.upload(w.buffer(), std::vector<float>(w.numel(), 0.01f));
  rt::Graph g(ctx);
  if (dir == kForward) nn::conv_transpose3d_forward(g, x, w, b, y, p);
  if (dir == kBackwardData) nn::conv_transpose3d_backward_data(g, y, w, x, p);
  if (dir == kBackwardWeight) nn::conv_transpose3d_backward_weight(g, x, y, w, b, p);
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_conv_transpose3d, forward, kForward)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv_transpose3d, backward_data, kBackwardData)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv_transpose3d, backward_weight, kBackwardWeight)->DenseRange(0, 2)->Apply(bench::repeated);

}  // namespace
