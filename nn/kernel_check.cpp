#include "nn/kernel_check.h"

#include <cmath>
#include <random>

#include "nn/activation.h"
#include "nn/adam.h"
#include "nn/axpy.h"
#include "nn/bilinear.h"
#include "nn/concat.h"
#include "nn/conv2d.h"
#include "nn/conv_transpose3d.h"
#include "nn/iou.h"
#include "nn/linear.h"
#include "nn/losses.h"
#include "nn/perspective_projection.h"
#include "nn/reduce_sum.h"
#include "nn/upsample_nearest2x.h"

namespace ptn::nn {
namespace {

std::vector<double> wide(const std::vector<float>& v) { return {v.begin(), v.end()}; }

// A tensor filled with random values, remembered on the host for the reference.
struct Input {
  Tensor tensor;
  std::vector<float> host;
  Input(rt::Context& ctx, Shape shape, std::uint32_t seed)
      : tensor(ctx, shape, "check input"), host(random_floats(numel(shape), seed)) {
    ctx.upload(tensor.buffer(), host);
  }
};

constexpr double kTolerance = 1e-5;
const char* variant_name(GemmVariant v) {
  return v == GemmVariant::Lanes ? "lanes" : v == GemmVariant::Columns ? "columns" : "tiled";
}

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
                 relative_l2_error(ctx.download<float>(y.buffer()),
                                   conv2d_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p)),
                 kTolerance});
  out.push_back({"conv2d_backward_data", variant_name(v),
                 relative_l2_error(ctx.download<float>(dx.buffer()),
                                   conv2d_backward_data_reference(wide(dy.host), xs, wide(w.host), ws, p)),
                 kTolerance});
  out.push_back({"conv2d_backward_weight", variant_name(v),
                 relative_l2_error(ctx.download<float>(dw.buffer()),
                                   conv2d_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws, p)),
                 kTolerance});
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
  out.push_back(
      {"conv_transpose3d_forward", variant_name(v),
       relative_l2_error(ctx.download<float>(y.buffer()),
                         conv_transpose3d_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p)),
       kTolerance});
  out.push_back({"conv_transpose3d_backward_data", variant_name(v),
                 relative_l2_error(ctx.download<float>(dx.buffer()),
                                   conv_transpose3d_backward_data_reference(wide(dy.host), xs, wide(w.host), ws, p)),
                 kTolerance});
  out.push_back({"conv_transpose3d_backward_weight", variant_name(v),
                 relative_l2_error(ctx.download<float>(dw.buffer()),
                                   conv_transpose3d_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws, p)),
                 kTolerance});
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
  out.push_back(
      {"linear_forward", variant_name(v),
       relative_l2_error(ctx.download<float>(y.buffer()),
                         linear_forward_reference(wide(x.host), xs, wide(w.host), ws, wide(b.host), p.activation)),
       kTolerance});
  out.push_back({"linear_backward_data", variant_name(v),
                 relative_l2_error(ctx.download<float>(dx.buffer()),
                                   linear_backward_data_reference(wide(dy.host), xs, wide(w.host), ws)),
                 kTolerance});
  out.push_back({"linear_backward_weight", variant_name(v),
                 relative_l2_error(ctx.download<float>(dw.buffer()),
                                   linear_backward_weight_reference(wide(x.host), xs, wide(dy.host), ws)),
                 kTolerance});
}

// bilinear (outer_product, then linear's GEMM) with relu, all four gradients.
void check_bilinear(rt::Context& ctx, GemmVariant v, std::vector<KernelCheck>& out) {
  const Shape x1s{3, 5}, x2s{3, 3}, ws{7, 5, 3}, ys{3, 7};
  const BilinearParams p{Activation::Relu, v};
  Input x1(ctx, x1s, 29), x2(ctx, x2s, 30), w(ctx, ws, 31), b(ctx, {7}, 32), dy(ctx, ys, 33);
  Tensor y(ctx, ys, "y"), dx1(ctx, x1s, "dx1"), dx2(ctx, x2s, "dx2"), dw(ctx, ws, "dw"), db(ctx, {7}, "db");
  rt::Graph g(ctx);
  bilinear_forward(g, x1.tensor, x2.tensor, w.tensor, b.tensor, y, p);
  bilinear_backward(g, x1.tensor, x2.tensor, w.tensor, dy.tensor, {dx1, dx2, dw, db}, p);
  g.run();
  const auto want = bilinear_backward_reference(wide(x1.host), wide(x2.host), wide(w.host), ws, wide(dy.host));
  const auto got = [&](const Tensor& t) { return ctx.download<float>(t.buffer()); };
  const std::vector<double> y_want =
      bilinear_forward_reference(wide(x1.host), wide(x2.host), wide(w.host), ws, wide(b.host), p.activation);
  out.push_back({"bilinear_forward", variant_name(v), relative_l2_error(got(y), y_want), kTolerance});
  out.push_back({"bilinear_backward dx1", variant_name(v), relative_l2_error(got(dx1), want.dx1), kTolerance});
  out.push_back({"bilinear_backward dx2", variant_name(v), relative_l2_error(got(dx2), want.dx2), kTolerance});
  out.push_back({"bilinear_backward dweight", variant_name(v), relative_l2_error(got(dw), want.dweight), kTolerance});
  out.push_back({"bilinear_backward dbias", variant_name(v), relative_l2_error(got(db), want.dbias), kTolerance});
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
  out.push_back({"axpy", "", relative_l2_error(ctx.download<float>(y.tensor.buffer()), wide(want)), 1e-7});
  out.push_back(
      {"reduce_sum", "", relative_l2_error(ctx.download<float>(sum), {reduce_sum_reference(want)}), kTolerance});
}

// Projection of a smooth positive volume (away from ties) through 5 views.
void check_projection(rt::Context& ctx, std::vector<KernelCheck>& out) {
  const Shape vs{2, 1, 9, 11, 10};
  std::vector<float> volume(numel(vs));
  for (std::size_t i = 0; i < volume.size(); ++i) volume[i] = 0.5f + 0.4f * std::sin(0.37f * float(i));
  const std::vector<View> views = view_set(5, 30.0, 40.0);
  const Camera camera = camera_preset(CameraPreset::Contained);
  const SamplingGrid grid = sampling_grid(camera, 7, 8, 6);
  const std::vector<float> cameras = projection_cameras(camera, views, vs[0]);
  const Shape ss{vs[0], 5, grid.height, grid.width};
  Tensor tv(ctx, vs, "volume"), tc(ctx, {vs[0], 5, 4, 4}, "cameras"), ts(ctx, ss, "silhouettes"), tg(ctx, vs, "grad");
  ctx.upload(tv.buffer(), volume);
  ctx.upload(tc.buffer(), cameras);
  Input gs(ctx, ss, 15);
  rt::Graph g(ctx);
  const rt::BufferView argmax = g.scratch(numel(ss) * sizeof(std::uint32_t), "argmax");
  const rt::BufferView scratch = g.scratch(perspective_projection_backward_scratch_bytes(vs), "scratch");
  perspective_projection_forward(g, tv, tc, grid, ts, argmax);
  perspective_projection_backward(g, gs.tensor, argmax, tc, grid, scratch, tg);
  g.run();
  const auto ref = perspective_projection_forward_reference(wide(volume), vs, wide(cameras), 5, grid);
  out.push_back({"perspective_projection_forward", "",
                 relative_l2_error(ctx.download<float>(ts.buffer()), ref.silhouettes), 1e-5});
  out.push_back(
      {"perspective_projection_backward", "",
       relative_l2_error(ctx.download<float>(tg.buffer()), perspective_projection_backward_reference(
                                                               wide(gs.host), ref.argmax, wide(cameras), 5, grid, vs)),
       1e-5});
}

void check_losses(rt::Context& ctx, std::vector<KernelCheck>& out) {
  const Shape ps{2, 3, 5, 7}, ms{2, 4, 5, 7};
  Input pred(ctx, ps, 16), masks(ctx, ms, 17), vpred(ctx, {2, 1, 3, 4, 5}, 18), vtarget(ctx, {2, 1, 3, 4, 5}, 19);
  const std::vector<std::uint32_t> views{3, 0, 2};
  rt::Buffer tviews = ctx.buffer(views.size() * sizeof(std::uint32_t), rt::MemoryKind::Device, "views");
  ctx.upload(tviews, views);
  Tensor grad(ctx, ps, "grad"), vgrad(ctx, {2, 1, 3, 4, 5}, "vgrad");
  rt::Buffer loss = ctx.buffer(sizeof(float), rt::MemoryKind::Device, "loss");
  rt::Buffer vloss = ctx.buffer(sizeof(float), rt::MemoryKind::Device, "vloss");
  rt::Graph g(ctx);
  projection_loss(g, pred.tensor, masks.tensor, tviews, grad, loss);
  volume_loss(g, vpred.tensor, vtarget.tensor, vgrad, vloss);
  g.run();
  std::vector<double> want_grad(numel(ps)), want_vgrad(numel({2, 1, 3, 4, 5}));
  const double want = projection_loss_reference(wide(pred.host), ps, masks.host, ms, views, 1.0, want_grad);
  const double vwant = volume_loss_reference(wide(vpred.host), 2, vtarget.host, 1.0, want_vgrad);
  out.push_back({"projection_loss", "", relative_l2_error(ctx.download<float>(grad.buffer()), want_grad), 1e-6});
  out.push_back({"projection_loss value", "", relative_l2_error(ctx.download<float>(loss), {want}), 1e-5});
  out.push_back({"volume_loss", "", relative_l2_error(ctx.download<float>(vgrad.buffer()), want_vgrad), 1e-6});
  out.push_back({"volume_loss value", "", relative_l2_error(ctx.download<float>(vloss), {vwant}), 1e-5});
}

void check_optimizer_and_metrics(rt::Context& ctx, std::vector<KernelCheck>& out) {
  const std::uint32_t n = 1001;
  Input param(ctx, {n}, 20), grad(ctx, {n}, 21), x(ctx, {3, 5, 7, 9}, 22), truth(ctx, {3, 5, 7, 9}, 23);
  Tensor m(ctx, {n}, "m"), v(ctx, {n}, "v"), y(ctx, {3, 5, 7, 9}, "y"), dx(ctx, {3, 5, 7, 9}, "dx"),
      iou_out(ctx, {3}, "iou");
  ctx.upload(m.buffer(), std::vector<float>(n, 0.0f));
  ctx.upload(v.buffer(), std::vector<float>(n, 0.0f));
  rt::Buffer hyper = ctx.buffer(kAdamHyperBytes, rt::MemoryKind::Device, "hyper");
  rt::Buffer nonfinite = ctx.buffer(sizeof(std::uint32_t), rt::MemoryKind::Device, "nonfinite");
  const AdamConfig config;
  adam_write_step(ctx, hyper, config, 1);
  rt::Graph g(ctx);
  adam(g, param.tensor, grad.tensor, m, v, hyper, nonfinite);
  activation_forward(g, Activation::Tanh, x.tensor, y);
  activation_backward(g, Activation::Tanh, y, x.tensor, dx);
  const rt::BufferView counts = g.scratch(2 * 3 * sizeof(std::uint32_t), "counts");
  iou(g, y, truth.tensor, iou_out, counts, 0.0f);
  g.run();
  std::vector<double> p = wide(param.host), mm(n, 0.0), vv(n, 0.0);
  adam_reference(config, WeightDecay::L2, 1, wide(grad.host), p, mm, vv);
  out.push_back({"adam", "", relative_l2_error(ctx.download<float>(param.tensor.buffer()), p), 1e-6});
  std::vector<double> ys(x.host.size()), dxs(x.host.size());
  activation_forward_reference(Activation::Tanh, wide(x.host), ys);
  activation_backward_reference(Activation::Tanh, ys, wide(x.host), dxs);
  out.push_back({"activation_forward", "tanh", relative_l2_error(ctx.download<float>(y.buffer()), ys), 1e-6});
  out.push_back({"activation_backward", "tanh", relative_l2_error(ctx.download<float>(dx.buffer()), dxs), 1e-6});
  std::vector<double> ious(3);
  std::vector<std::uint32_t> want_counts(6);
  iou_reference(ctx.download<float>(y.buffer()), truth.host, 3, 0.0f, ious, want_counts);
  out.push_back({"iou", "", relative_l2_error(ctx.download<float>(iou_out.buffer()), ious), 1e-6});
}

// The copies are exact; upsample's backward adds 4 floats. Widths of whole vec4s take the
// vec4 path, others the float path.
void check_upsample_and_concat(rt::Context& ctx, bool vec4, std::vector<KernelCheck>& out) {
  const char* variant = vec4 ? "vec4" : "float";
  const Shape xs = vec4 ? Shape{2, 3, 4, 8} : Shape{3, 5, 7, 9}, ys = upsample_nearest2x_shape(xs);
  const std::uint32_t b = 3, a = vec4 ? 8 : 5, c = vec4 ? 4 : 7;
  Input x(ctx, xs, 24), dy(ctx, ys, 25), x1(ctx, {b, a}, 26), x2(ctx, {b, c}, 27), dc(ctx, {b, a + c}, 28);
  Tensor y(ctx, ys, "y"), dx(ctx, xs, "dx"), cat(ctx, {b, a + c}, "cat"), d1(ctx, {b, a}, "dx1"),
      d2(ctx, {b, c}, "dx2");
  rt::Graph g(ctx);
  upsample_nearest2x_forward(g, x.tensor, y);
  upsample_nearest2x_backward(g, dy.tensor, dx);
  concat_forward(g, x1.tensor, x2.tensor, cat);
  concat_backward(g, dc.tensor, d1, d2);
  g.run();
  std::vector<double> wy(numel(ys)), wdx(numel(xs)), wcat(b * (a + c)), w1(b * a), w2(b * c);
  upsample_nearest2x_forward_reference(wide(x.host), xs, wy);
  upsample_nearest2x_backward_reference(wide(dy.host), xs, wdx);
  concat_forward_reference(wide(x1.host), wide(x2.host), b, wcat);
  concat_backward_reference(wide(dc.host), b, w1, w2);
  std::vector<float> both = ctx.download<float>(d1.buffer()), second = ctx.download<float>(d2.buffer());
  both.insert(both.end(), second.begin(), second.end());
  w1.insert(w1.end(), w2.begin(), w2.end());
  out.push_back({"upsample_nearest2x_forward", variant, relative_l2_error(ctx.download<float>(y.buffer()), wy), 0});
  out.push_back(
      {"upsample_nearest2x_backward", variant, relative_l2_error(ctx.download<float>(dx.buffer()), wdx), 1e-6});
  out.push_back({"concat_forward", variant, relative_l2_error(ctx.download<float>(cat.buffer()), wcat), 0});
  out.push_back({"concat_backward", variant, relative_l2_error(both, w1), 0});
}

}  // namespace

std::vector<float> random_floats(std::size_t n, std::uint32_t seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::vector<float> v(n);
  for (auto& x : v) {
    // What libstdc++'s uniform_real_distribution<float> computes, the same bits, without
    // the long-double logarithm its generate_canonical takes for every value.
    float u = static_cast<float>(rng()) / 4294967296.0f;
    if (u >= 1.0f) u = std::nextafter(1.0f, 0.0f);
    x = u * (hi - lo) + lo;
  }
  return v;
}

double relative_l2_error(const std::vector<float>& got, const std::vector<double>& want) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    num += (got.at(i) - want[i]) * (got.at(i) - want[i]);
    den += want[i] * want[i];
  }
  return den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

std::vector<KernelCheck> check_kernels(rt::Context& context) {
  std::vector<KernelCheck> out;
  for (GemmVariant v : {GemmVariant::Lanes, GemmVariant::Tiled, GemmVariant::Columns}) {
    check_conv2d(context, v, out);
    check_conv_transpose3d(context, v, out);
    check_linear(context, v, out);
    check_bilinear(context, v, out);
  }
  check_elementwise(context, out);
  check_projection(context, out);
  check_losses(context, out);
  check_optimizer_and_metrics(context, out);
  for (bool vec4 : {false, true}) check_upsample_and_concat(context, vec4, out);
  return out;
}

}  // namespace ptn::nn
