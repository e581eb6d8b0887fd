// conv2d forward, backward-data and backward-weight at the paper's encoder layers, batch 6,
// and the rotator's decoder layers (f_dim 64: image decoder, then the mask decoder's last), batch 8.
#include "bench_util.h"
#include "nn/conv2d.h"

namespace {

using namespace ptn;

struct Layer {
  const char* name;
  nn::Shape x, w;
  std::uint32_t stride;
};
const Layer kLayers[] = {{"conv1", {6, 3, 64, 64}, {64, 3, 5, 5}, 2},
                         {"conv2", {6, 64, 32, 32}, {128, 64, 5, 5}, 2},
                         {"conv3", {6, 128, 16, 16}, {256, 128, 5, 5}, 2},
                         {"image_decoder.conv1", {8, 256, 16, 16}, {128, 256, 5, 5}, 1},
                         {"image_decoder.conv2", {8, 128, 32, 32}, {64, 128, 5, 5}, 1},
                         {"image_decoder.conv3", {8, 64, 64, 64}, {3, 64, 5, 5}, 1},
                         {"mask_decoder.conv3", {8, 32, 64, 64}, {1, 32, 5, 5}, 1}};

enum Direction { kForward, kBackwardData, kBackwardWeight };

void BM_conv2d(benchmark::State& state, Direction dir) {
  rt::Context& ctx = bench::context();
  const Layer& l = kLayers[state.range(0)];
  state.SetLabel(l.name);
  nn::Conv2dParams p;
  p.stride = {l.stride, l.stride};
  p.padding = {2, 2};
  p.activation = nn::Activation::Relu;
  const nn::Shape ys = nn::conv2d_output_shape(l.x, l.w, p);
  nn::Tensor x(ctx, l.x, "x"), w(ctx, l.w, "w"), b(ctx, {l.w[0]}, "b"), y(ctx, ys, "y");
  ctx.upload(x.buffer(), std::vector<float>(x.numel(), 0.5f));
  ctx.upload(w.buffer(), std::vector<float>(w.numel(), 0.01f));
  rt::Graph g(ctx);
  if (dir == kForward) nn::conv2d_forward(g, x, w, b, y, p);
  if (dir == kBackwardData) nn::conv2d_backward_data(g, y, w, x, p);
  if (dir == kBackwardWeight) nn::conv2d_backward_weight(g, x, y, w, b, p);
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_conv2d, forward, kForward)->DenseRange(0, 6)->Apply(bench::repeated);
// conv1's input gradient is never needed (the input is the image).
BENCHMARK_CAPTURE(BM_conv2d, backward_data, kBackwardData)->DenseRange(1, 6)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv2d, backward_weight, kBackwardWeight)->DenseRange(0, 6)->Apply(bench::repeated);

}  // namespace
