#include "nn/kernel_check.h"

#include <cmath>
#include <random>

#include "nn/axpy.h"
#include "nn/conv2d.h"
#include "nn/conv_transpose3d.h"
#include "nn/linear.h"
#include "nn/reduce_sum.h"

namespace ptn::nn {
namespace {

std::vector<float> random_floats(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(rng);
  return v;
}

double rel_l2(const std::vector<float>& got, const std::vector<double>& want) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    num += (got[i] - want[i]) * (got[i] - want[i]);
    den += want[i] * want[i];
  }
  return std::sqrt(num / std::max(den, 1e-300));
}

std::vector<double> wide(const std::vector<float>& v) { return {v.begin(), v.end()}; }

// A tensor filled with random values, remembered on the host for the reference.
struct Input {
  Tensor tensor;
  std::vector<float> host;
  Input(rt::Context& ctx, Shape shape, std::uint32_t seed) : tensor(ctx, shape, "check input"), host(random_floats(numel(shape), seed)) {
    ctx.upload(tensor.buffer(), host);
  }
};

constexpr double kTolerance = 1e-5;
const char* variant_name(GemmVariant v) { return v == GemmVariant::Lanes ? "lanes" : "tiled"; }

void check_conv2d(rt::Context& ctx, GemmVariant v, std::vector<KernelCheck>& out) {
  const Shape xs{2, 3, 13, 11}, ws{5, 3, 3, 4};
  Conv2dParams p;
  p.stride = {2, 1};
  p.padding = {1, 2};
  p.activation = Activation::Relu;
  p.variant = v;
  const Shape ys = conv2d_output_shape(xs, ws, p);
  Input x(ctx, xs, 1), w(ctx, ws, 2), b(ctx, {ws[0]}, 3), dy(ctx, ys, 4);
  Tensor y(ctx, ys, "y"), dx(ctx, xs, "dx"), dw(ctx, ws, "dw");
  rt::Graph g(ctx);
  conv2d_forward(g, x.tensor, w.tensor, b.tensor, y, p);
  conv2d_backward_data(g, dy.tensor, w.tensor, dx, p);
  conv2d_backward_weight(g, x.tensor, dy.tensor, dw, {}, p);
  g.run();
  out.push_back({"conv2d_forward", variant_name(v),
                 rel_l2(ctx.download<float>(y.buffer()), conv2d_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p)), kTolerance});
  out.push_back({"conv2d_backward_data", variant_name(v),
                 rel_l2(ctx.download<float>(dx.buffer()), conv2d_backward_data_reference(wide(dy.host), xs, wide(w.host), ws, p)), kTolerance});
  out.push_back({"conv2d_backward_weight", variant_name(v),
                 rel_l2(ctx.download<float>(dw.buffer()), conv2d_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws, p)), kTolerance});
}

void check_conv_transpose3d(rt::Context& ctx, GemmVariant v, std::vector<KernelCheck>& out) {
  const Shape xs{2, 3, 3, 4, 2}, ws{3, 4, 3, 2, 5};
  ConvTranspose3dParams p;
  p.stride = {2, 1, 3};
  p.padding = {1, 0, 1};
  p.output_padding = {1, 0, 2};
  p.activation = Activation::Sigmoid;
  p.variant = v;
  const Shape ys = conv_transpose3d_output_shape(xs, ws, p);
  Input x(ctx, xs, 5), w(ctx, ws, 6), b(ctx, {ws[1]}, 7), dy(ctx, ys, 8);
  Tensor y(ctx, ys, "y"), dx(ctx, xs, "dx"), dw(ctx, ws, "dw");
  rt::Graph g(ctx);
  conv_transpose3d_forward(g, x.tensor, w.tensor, b.tensor, y, p);
  conv_transpose3d_backward_data(g, dy.tensor, w.tensor, dx, p);
  conv_transpose3d_backward_weight(g, x.tensor, dy.tensor, dw, {}, p);
  g.run();
  out.push_back({"conv_transpose3d_forward", variant_name(v),
                 rel_l2(ctx.download<float>(y.buffer()),
                        conv_transpose3d_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p)), kTolerance});
  out.push_back({"conv_transpose3d_backward_data", variant_name(v),
                 rel_l2(ctx.download<float>(dx.buffer()),
                        conv_transpose3d_backward_data_reference(wide(dy.host), xs, wide(w.host), ws, p)), kTolerance});
  out.push_back({"conv_transpose3d_backward_weight", variant_name(v),
                 rel_l2(ctx.download<float>(dw.buffer()),
                        conv_transpose3d_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws, p)), kTolerance});
}

void check_linear(rt::Context& ctx, GemmVariant v, std::vector<KernelCheck>& out) {
  const Shape xs{6, 100}, ws{37, 100};
  const LinearParams p{Activation::Tanh, v};
  Input x(ctx, xs, 9), w(ctx, ws, 10), b(ctx, {ws[0]}, 11), dy(ctx, {6, 37}, 12);
  Tensor y(ctx, {6, 37}, "y"), dx(ctx, xs, "dx"), dw(ctx, ws, "dw");
  rt::Graph g(ctx);
  linear_forward(g, x.tensor, w.tensor, b.tensor, y, p);
  linear_backward_data(g, dy.tensor, w.tensor, dx, p);
  linear_backward_weight(g, x.tensor, dy.tensor, dw, {}, p);
  g.run();
  out.push_back({"linear_forward", variant_name(v),
                 rel_l2(ctx.download<float>(y.buffer()), linear_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p.activation)), kTolerance});
  out.push_back({"linear_backward_data", variant_name(v),
                 rel_l2(ctx.download<float>(dx.buffer()), linear_backward_data_reference(wide(dy.host), xs, wide(w.host), ws)), kTolerance});
  out.push_back({"linear_backward_weight", variant_name(v),
                 rel_l2(ctx.download<float>(dw.buffer()), linear_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws)), kTolerance});
}

void check_elementwise(rt::Context& ctx, std::vector<KernelCheck>& out) {
  const std::uint32_t n = 100003;
  Input x(ctx, {n}, 13), y(ctx, {n}, 14);
  rt::Buffer scratch = ctx.buffer(reduce_sum_scratch_bytes(ctx, n), rt::MemoryKind::Device, "scratch");
  rt::Buffer sum = ctx.buffer(sizeof(float), rt::MemoryKind::Device, "sum");
  rt::Graph g(ctx);
  axpy(g, 0.5f, x.tensor.buffer(), y.tensor.buffer(), n);
  reduce_sum(g, y.tensor.buffer(), n, scratch, sum);
  g.run();
  std::vector<float> want(y.host);
  axpy_reference(0.5f, x.host, want);
  out.push_back({"axpy", "", rel_l2(ctx.download<float>(y.tensor.buffer()), wide(want)), 1e-7});
  out.push_back({"reduce_sum", "", rel_l2(ctx.download<float>(sum), {reduce_sum_reference(want)}), kTolerance});
}

}  // namespace

std::vector<KernelCheck> check_kernels(rt::Context& context) {
  std::vector<KernelCheck> out;
  for (GemmVariant v : {GemmVariant::Lanes, GemmVariant::Tiled}) {
    check_conv2d(context, v, out);
    check_conv_transpose3d(context, v, out);
    check_linear(context, v, out);
  }
  check_elementwise(context, out);
  return out;
}

}  // namespace ptn::nn
