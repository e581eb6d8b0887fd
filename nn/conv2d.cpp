#include "nn/conv2d.h"

#include "nn/activation.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

void check2d(bool ok, const std::string& what) {
  if (!ok) throw rt::Error("conv2d: " + what);
}

// x as the large side, y as the small side of the GEMM geometry, depth 1.
ConvGeometry geometry(const Shape& xs, const Shape& ws, const Conv2dParams& p) {
  check2d(xs.size() == 4 && ws.size() == 4, "x must be [B, IC, H, W] and weight [OC, IC, KH, KW], got x " +
                                                to_string(xs) + " and weight " + to_string(ws));
  check2d(xs[1] == ws[1], "x has " + std::to_string(xs[1]) + " channels, weight expects " + std::to_string(ws[1]));
  check2d(p.stride[0] > 0 && p.stride[1] > 0, "stride must be positive");
  const Shape ys = conv2d_output_shape(xs, ws, p);
  ConvGeometry g;
  g.batch = xs[0];
  g.large_c = xs[1];
  g.small_c = ws[0];
  g.large = {1, xs[2], xs[3]};
  g.small = {1, ys[2], ys[3]};
  g.kernel = {1, ws[2], ws[3]};
  g.stride = {1, p.stride[0], p.stride[1]};
  g.pad = {0, p.padding[0], p.padding[1]};
  return g;
}

}  // namespace

Shape conv2d_output_shape(const Shape& x, const Shape& w, const Conv2dParams& p) {
  check2d(x.size() == 4 && w.size() == 4, "x must be [B, IC, H, W] and weight [OC, IC, KH, KW]");
  const auto out = [&](std::uint32_t in, std::uint32_t k, std::uint32_t s, std::uint32_t pad) {
    check2d(in + 2 * pad >= k,
            "kernel " + std::to_string(k) + " larger than the padded input " + std::to_string(in + 2 * pad));
    return (in + 2 * pad - k) / s + 1;
  };
  return {x[0], w[0], out(x[2], w[2], p.stride[0], p.padding[0]), out(x[3], w[3], p.stride[1], p.padding[1])};
}

void conv2d_forward(rt::Graph& g, const TensorView& x, const TensorView& w, const TensorView& bias, const TensorView& y,
                    const Conv2dParams& p) {
  const ConvGeometry geo = geometry(x.shape, w.shape, p);
  check_shape("conv2d_forward", "x", x, x.shape);
  check_shape("conv2d_forward", "weight", w, w.shape);
  check_shape("conv2d_forward", "y", y, conv2d_output_shape(x.shape, w.shape, p));
  if (bias.view.buffer) check_shape("conv2d_forward", "bias", bias, {w.shape[0]});
  conv_gather(g, geo, w.view, x.view, bias.view, y.view, conv_options(p, "conv2d_forward", false, p.activation));
}

void conv2d_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& w, const TensorView& dx,
                          const Conv2dParams& p) {
  const ConvGeometry geo = geometry(dx.shape, w.shape, p);
  check_shape("conv2d_backward_data", "dy", dy, conv2d_output_shape(dx.shape, w.shape, p));
  check_shape("conv2d_backward_data", "dx", dx, dx.shape);
  ConvOptions o = conv_options(p, "conv2d_backward_data");
  // Stride 1: dx is dy convolved with the weight transposed and flipped, padded by
  // kernel - 1 - pad: one GEMM and no column buffer, where the scatter would run a GEMM
  // of k = output channels (3 in the decoders' last layers) and a col2im pass.
  if (p.stride == std::array<std::uint32_t, 2>{1, 1} && p.padding[0] < w.shape[2] && p.padding[1] < w.shape[3]) {
    ConvGeometry flipped = geo;
    std::swap(flipped.small, flipped.large);
    std::swap(flipped.small_c, flipped.large_c);
    flipped.pad = {0, w.shape[2] - 1 - p.padding[0], w.shape[3] - 1 - p.padding[1]};
    o.flip = true;
    conv_gather(g, flipped, w.view, dy.view, {}, dx.view, o);
    return;
  }
  conv_scatter(g, geo, w.view, dy.view, {}, dx.view, o);
}

void conv2d_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy, const TensorView& dw,
                            const TensorView& db, const Conv2dParams& p, bool accumulate) {
  const ConvGeometry geo = geometry(x.shape, dw.shape, p);
  check_shape("conv2d_backward_weight", "dy", dy, conv2d_output_shape(x.shape, dw.shape, p));
  check_shape("conv2d_backward_weight", "dweight", dw, dw.shape);
  conv_weight_grad(g, geo, dy.view, x.view, dw.view, conv_options(p, "conv2d_backward_weight", accumulate));
  if (db.view.buffer) {
    check_shape("conv2d_backward_weight", "dbias", db, {dw.shape[0]});
    bias_grad(g, geo.batch, geo.small_c, geo.small_size(), dy.view, db.view, accumulate, "conv2d_backward_bias");
  }
}

namespace {

// Calls f(x index, weight index, y index) for every multiply-add of the convolution.
template <class F>
void for_each_tap(const Shape& xs, const Shape& ws, const Conv2dParams& p, F f) {
  const Shape ys = conv2d_output_shape(xs, ws, p);
  for (std::uint32_t b = 0; b < ys[0]; ++b)
    for (std::uint32_t oc = 0; oc < ys[1]; ++oc)
      for (std::uint32_t oy = 0; oy < ys[2]; ++oy)
        for (std::uint32_t ox = 0; ox < ys[3]; ++ox)
          for (std::uint32_t ic = 0; ic < xs[1]; ++ic)
            for (std::uint32_t ky = 0; ky < ws[2]; ++ky)
              for (std::uint32_t kx = 0; kx < ws[3]; ++kx) {
                const long iy = long(oy) * p.stride[0] - p.padding[0] + ky;
                const long ix = long(ox) * p.stride[1] - p.padding[1] + kx;
                if (iy < 0 || ix < 0 || iy >= long(xs[2]) || ix >= long(xs[3])) continue;
                f(((b * xs[1] + ic) * xs[2] + iy) * xs[3] + ix, ((oc * ws[1] + ic) * ws[2] + ky) * ws[3] + kx,
                  ((b * ys[1] + oc) * ys[2] + oy) * ys[3] + ox);
              }
}

}  // namespace

std::vector<double> conv2d_forward_reference(const std::vector<double>& x, const Shape& xs,
                                             const std::vector<double>& w, const Shape& ws,
                                             const std::vector<double>& bias, const Conv2dParams& p) {
  const Shape ys = conv2d_output_shape(xs, ws, p);
  std::vector<double> y(numel(ys), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { y[yi] += x[xi] * w[wi]; });
  const std::uint64_t positions = std::uint64_t{ys[2]} * ys[3];
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = activation_reference(p.activation, y[i] + (bias.empty() ? 0.0 : bias[(i / positions) % ys[1]]));
  return y;
}

std::vector<double> conv2d_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                   const std::vector<double>& w, const Shape& ws,
                                                   const Conv2dParams& p) {
  std::vector<double> dx(numel(xs), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { dx[xi] += dy[yi] * w[wi]; });
  return dx;
}

std::vector<double> conv2d_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                     const std::vector<double>& dy, const Shape& ws,
                                                     const Conv2dParams& p) {
  std::vector<double> dw(numel(ws), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { dw[wi] += dy[yi] * x[xi]; });
  return dw;
}

}  // namespace ptn::nn
