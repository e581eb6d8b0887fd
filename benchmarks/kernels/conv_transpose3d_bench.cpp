// conv_transpose3d forward, backward-data and backward-weight at the paper's decoder layers,
// batch 6; and two of its memory-bound parts alone: the forward's conv_col2im and bias_grad.
#include "bench_util.h"
#include "nn/conv_gemm.h"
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

enum Direction { kForward, kBackwardData, kBackwardWeight, kCol2im };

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
  if (dir == kForward || dir == kCol2im) nn::conv_transpose3d_forward(g, x, w, b, y, p);
  if (dir == kBackwardData) nn::conv_transpose3d_backward_data(g, y, w, x, p);
  if (dir == kBackwardWeight) nn::conv_transpose3d_backward_weight(g, x, y, w, b, p);
  bench::run_timed(state, g, dir == kCol2im ? "col2im" : "");
}

// deconv1's backward-data with 255, 256 and 257 output channels: the weight's rows are
// channels x 64 floats, so 256 puts them 64 KiB apart (nn/conv_gemm.cpp pads a copy).
void BM_conv_transpose3d_channels(benchmark::State& state) {
  rt::Context& ctx = bench::context();
  const auto c = static_cast<std::uint32_t>(state.range(0));
  state.SetLabel("deconv1, " + std::to_string(c) + " channels");
  const nn::Shape xs{6, 512, 3, 3, 3}, ws{512, c, 4, 4, 4};
  const nn::ConvTranspose3dParams p;
  nn::Tensor dx(ctx, xs, "dx"), w(ctx, ws, "w"), dy(ctx, nn::conv_transpose3d_output_shape(xs, ws, p), "dy");
  ctx.upload(dy.buffer(), std::vector<float>(dy.numel(), 0.5f));
  ctx.upload(w.buffer(), std::vector<float>(w.numel(), 0.01f));
  rt::Graph g(ctx);
  nn::conv_transpose3d_backward_data(g, dy, w, dx, p);
  bench::run_timed(state, g);
}

// The bias gradient of each layer's output, dy [6, channels, positions].
void BM_bias_grad(benchmark::State& state) {
  rt::Context& ctx = bench::context();
  const Layer& l = kLayers[state.range(0)];
  state.SetLabel(l.name);
  nn::ConvTranspose3dParams p;
  p.stride = {l.stride, l.stride, l.stride};
  p.padding = {l.pad, l.pad, l.pad};
  const nn::Shape ys = nn::conv_transpose3d_output_shape(l.x, l.w, p);
  nn::Tensor dy(ctx, ys, "dy"), db(ctx, {l.w[1]}, "db");
  ctx.upload(dy.buffer(), std::vector<float>(dy.numel(), 0.5f));
  rt::Graph g(ctx);
  nn::bias_grad(g, ys[0], ys[1], std::uint64_t{ys[2]} * ys[3] * ys[4], dy.buffer(), db.buffer(), false, "bias_grad");
  bench::run_timed(state, g);
}
BENCHMARK_CAPTURE(BM_conv_transpose3d, forward, kForward)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv_transpose3d, backward_data, kBackwardData)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv_transpose3d, backward_weight, kBackwardWeight)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK_CAPTURE(BM_conv_transpose3d, conv_col2im, kCol2im)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK(BM_bias_grad)->DenseRange(0, 2)->Apply(bench::repeated);
BENCHMARK(BM_conv_transpose3d_channels)->DenseRange(255, 257)->Apply(bench::repeated);

}  // namespace
