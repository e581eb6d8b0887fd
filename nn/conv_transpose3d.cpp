#include "nn/conv_transpose3d.h"

#include "nn/activation.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

void check3d(bool ok, const std::string& what) {
  if (!ok) throw rt::Error("conv_transpose3d: " + what);
}

// x as the small side, y as the large side of the GEMM geometry.
ConvGeometry geometry(const Shape& xs, const Shape& ws, const ConvTranspose3dParams& p) {
  const Shape ys = conv_transpose3d_output_shape(xs, ws, p);
  ConvGeometry g;
  g.batch = xs[0];
  g.small_c = xs[1];
  g.large_c = ws[1];
  g.small = {xs[2], xs[3], xs[4]};
  g.large = {ys[2], ys[3], ys[4]};
  g.kernel = {ws[2], ws[3], ws[4]};
  g.stride = p.stride;
  g.pad = p.padding;
  return g;
}

// Calls f(x index, weight index, y index) for every multiply-add of the transposed convolution.
template <class F>
void for_each_tap(const Shape& xs, const Shape& ws, const ConvTranspose3dParams& p, F f) {
  const Shape ys = conv_transpose3d_output_shape(xs, ws, p);
  for (std::uint32_t b = 0; b < xs[0]; ++b)
    for (std::uint32_t ic = 0; ic < xs[1]; ++ic)
      for (std::uint32_t id = 0; id < xs[2]; ++id)
        for (std::uint32_t ih = 0; ih < xs[3]; ++ih)
          for (std::uint32_t iw = 0; iw < xs[4]; ++iw)
            for (std::uint32_t oc = 0; oc < ws[1]; ++oc)
              for (std::uint32_t kd = 0; kd < ws[2]; ++kd)
                for (std::uint32_t kh = 0; kh < ws[3]; ++kh)
                  for (std::uint32_t kw = 0; kw < ws[4]; ++kw) {
                    const long od = long(id) * p.stride[0] - p.padding[0] + kd;
                    const long oh = long(ih) * p.stride[1] - p.padding[1] + kh;
                    const long ow = long(iw) * p.stride[2] - p.padding[2] + kw;
                    if (od < 0 || oh < 0 || ow < 0 || od >= long(ys[2]) || oh >= long(ys[3]) || ow >= long(ys[4]))
                      continue;
                    f((((b * xs[1] + ic) * xs[2] + id) * xs[3] + ih) * xs[4] + iw,
                      (((ic * ws[1] + oc) * ws[2] + kd) * ws[3] + kh) * ws[4] + kw,
                      (((b * ys[1] + oc) * ys[2] + od) * ys[3] + oh) * ys[4] + ow);
                  }
}

}  // namespace

Shape conv_transpose3d_output_shape(const Shape& x, const Shape& w, const ConvTranspose3dParams& p) {
  check3d(x.size() == 5 && w.size() == 5, "x must be [B, IC, D, H, W] and weight [IC, OC, KD, KH, KW], got x " +
                                              to_string(x) + " and weight " + to_string(w));
  check3d(x[1] == w[0], "x has " + std::to_string(x[1]) + " channels, weight expects " + std::to_string(w[0]));
  Shape y{x[0], w[1], 0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    check3d(p.stride[d] > 0, "stride must be positive");
    check3d(p.output_padding[d] < p.stride[d], "output padding must be smaller than the stride");
    const long size = long(x[2 + d] - 1) * p.stride[d] - 2 * long(p.padding[d]) + w[2 + d] + p.output_padding[d];
    check3d(size > 0, "padding leaves no output");
    y[2 + d] = static_cast<std::uint32_t>(size);
  }
  return y;
}

void conv_transpose3d_forward(rt::Graph& g, const TensorView& x, const TensorView& w, const TensorView& bias,
                              const TensorView& y, const ConvTranspose3dParams& p) {
  const ConvGeometry geo = geometry(x.shape, w.shape, p);
  check_shape("conv_transpose3d_forward", "x", x, x.shape);
  check_shape("conv_transpose3d_forward", "weight", w, w.shape);
  check_shape("conv_transpose3d_forward", "y", y, conv_transpose3d_output_shape(x.shape, w.shape, p));
  if (bias.view.buffer) check_shape("conv_transpose3d_forward", "bias", bias, {w.shape[1]});
  conv_scatter(g, geo, w.view, x.view, bias.view, y.view,
               conv_options(p, "conv_transpose3d_forward", false, p.activation));
}

void conv_transpose3d_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& w, const TensorView& dx,
                                    const ConvTranspose3dParams& p) {
  const ConvGeometry geo = geometry(dx.shape, w.shape, p);
  check_shape("conv_transpose3d_backward_data", "dy", dy, conv_transpose3d_output_shape(dx.shape, w.shape, p));
  check_shape("conv_transpose3d_backward_data", "dx", dx, dx.shape);
  conv_gather(g, geo, w.view, dy.view, {}, dx.view, conv_options(p, "conv_transpose3d_backward_data"));
}

void conv_transpose3d_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy, const TensorView& dw,
                                      const TensorView& db, const ConvTranspose3dParams& p, bool accumulate) {
  const ConvGeometry geo = geometry(x.shape, dw.shape, p);
  check_shape("conv_transpose3d_backward_weight", "dy", dy, conv_transpose3d_output_shape(x.shape, dw.shape, p));
  check_shape("conv_transpose3d_backward_weight", "dweight", dw, dw.shape);
  conv_weight_grad(g, geo, x.view, dy.view, dw.view, conv_options(p, "conv_transpose3d_backward_weight", accumulate));
  if (db.view.buffer) {
    check_shape("conv_transpose3d_backward_weight", "dbias", db, {dw.shape[1]});
    bias_grad(g, geo.batch, geo.large_c, geo.large_size(), dy.view, db.view, accumulate,
              "conv_transpose3d_backward_bias");
  }
}

std::vector<double> conv_transpose3d_forward_reference(const std::vector<double>& x, const Shape& xs,
                                                       const std::vector<double>& w, const Shape& ws,
                                                       const std::vector<double>& bias,
                                                       const ConvTranspose3dParams& p) {
  const Shape ys = conv_transpose3d_output_shape(xs, ws, p);
  std::vector<double> y(numel(ys), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { y[yi] += x[xi] * w[wi]; });
  const std::uint64_t positions = std::uint64_t{ys[2]} * ys[3] * ys[4];
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = activation_reference(p.activation, y[i] + (bias.empty() ? 0.0 : bias[(i / positions) % ys[1]]));
  return y;
}

std::vector<double> conv_transpose3d_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                             const std::vector<double>& w, const Shape& ws,
                                                             const ConvTranspose3dParams& p) {
  std::vector<double> dx(numel(xs), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { dx[xi] += dy[yi] * w[wi]; });
  return dx;
}

std::vector<double> conv_transpose3d_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                               const std::vector<double>& dy, const Shape& ws,
                                                               const ConvTranspose3dParams& p) {
  std::vector<double> dw(numel(ws), 0.0);
  for_each_tap(xs, ws, p, [&](std::size_t xi, std::size_t wi, std::size_t yi) { dw[wi] += dy[yi] * x[xi]; });
  return dw;
}

}  // namespace ptn::nn
