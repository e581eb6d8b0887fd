#include "nn/linear.h"

#include <algorithm>

#include "nn/activation.h"
#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/linear_backward_weight.h"

namespace ptn::nn {
namespace {

ConvGeometry geometry(const char* op, const Shape& xs, const Shape& ws) {
  if (xs.size() != 2 || ws.size() != 2)
    throw rt::Error(std::string(op) + ": x must be [B, IN] and weight [OUT, IN], got x " + to_string(xs) +
                    " and weight " + to_string(ws));
  if (xs[1] != ws[1])
    throw rt::Error(std::string(op) + ": x has " + std::to_string(xs[1]) + " features, weight expects " +
                    std::to_string(ws[1]));
  ConvGeometry g;
  g.batch = xs[0];
  g.large_c = xs[1];
  g.small_c = ws[0];
  return g;
}

// Batches up to this size take linear_backward_weight.comp; longer ones the GEMM, whose
// FMAs per stored value grow with the batch (measured crossover: docs/benchmarks.md,
// "Which variant runs where").
constexpr std::uint32_t kRankUpdateMaxBatch = 16;

// dW (+)= dy^T x by the rank-update shader, in parts of kLinearBackwardWeightBatch batch
// entries; false where its vec4 views do not apply (IN not a multiple of 4, unaligned views).
bool rank_update(rt::Graph& g, const ConvGeometry& geo, const TensorView& x, const TensorView& dy, const TensorView& dw,
                 const LinearParams& p, bool accumulate) {
  if (geo.batch > kRankUpdateMaxBatch || geo.large_c % 4 != 0 || x.view.offset % 16 != 0 || dw.view.offset % 16 != 0)
    return false;
  rt::Context& ctx = g.context();
  // CPU devices: one subgroup a workgroup, 8 rows per invocation, and many runs per
  // workgroup (lavapipe's cost per workgroup); GPUs: 64 invocations, 4 rows, one run.
  const bool cpu = resolve_variant(ctx, p.variant) != GemmVariant::Tiled;
  rt::KernelSpec spec;
  spec.workgroup = {cpu ? subgroup_workgroup(ctx) : std::min(64u, ctx.limits().max_workgroup_invocations), 1, 1};
  const std::uint32_t rows = cpu ? 8 : 4;
  spec.constants = {{3, rows}};
  const rt::Kernel& k = ctx.kernel(rt::fits_texel_view(ctx.limits(), x.view, 4) ? shaders::linear_backward_weight_texel4
                                                                                : shaders::linear_backward_weight,
                                   spec);
  const std::uint32_t quads = geo.large_c / 4, row_runs = (quads + spec.workgroup[0] - 1) / spec.workgroup[0];
  const std::uint32_t runs = cpu ? std::min<std::uint32_t>(row_runs, 128) : 1;  // per workgroup
  const std::array<std::uint32_t, 3> groups{(row_runs + runs - 1) / runs, (geo.small_c + rows - 1) / rows, 1};
  for (std::uint32_t first = 0; first < geo.batch; first += kLinearBackwardWeightBatch) {
    const std::uint32_t count = std::min(kLinearBackwardWeightBatch, geo.batch - first);
    const bool add = accumulate || first > 0;
    const double share = double(count) / geo.batch;
    g.dispatch(k, groups, {rt::in(dy.view), rt::in(x.view), add ? rt::inout(dw.view) : rt::out(dw.view)},
               shader::LinearBackwardWeightPush{first, count, geo.small_c, quads, runs, add ? 1u : 0u},
               {2.0 * geo.macs() * share, double(x.bytes() + dy.bytes()) * share + double(dw.bytes()) * (add ? 2 : 1)},
               first == 0 && count == geo.batch ? "linear_backward_weight"
                                                : "linear_backward_weight batch " + std::to_string(first) + "+");
  }
  return true;
}

}  // namespace

void linear_forward(rt::Graph& g, const TensorView& x, const TensorView& w, const TensorView& bias, const TensorView& y,
                    const LinearParams& p) {
  const ConvGeometry geo = geometry("linear_forward", x.shape, w.shape);
  check_shape("linear_forward", "x", x, x.shape);
  check_shape("linear_forward", "weight", w, w.shape);
  check_shape("linear_forward", "y", y, {x.shape[0], w.shape[0]});
  if (bias.view.buffer) check_shape("linear_forward", "bias", bias, {w.shape[0]});
  conv_gather(g, geo, w.view, x.view, bias.view, y.view, conv_options(p, "linear_forward", false, p.activation));
}

void linear_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& w, const TensorView& dx,
                          const LinearParams& p, bool accumulate) {
  const ConvGeometry geo = geometry("linear_backward_data", dx.shape, w.shape);
  check_shape("linear_backward_data", "dy", dy, {dx.shape[0], w.shape[0]});
  check_shape("linear_backward_data", "dx", dx, dx.shape);
  conv_scatter(g, geo, w.view, dy.view, {}, dx.view, conv_options(p, "linear_backward_data", accumulate));
}

void linear_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy, const TensorView& dw,
                            const TensorView& db, const LinearParams& p, bool accumulate) {
  const ConvGeometry geo = geometry("linear_backward_weight", x.shape, dw.shape);
  check_shape("linear_backward_weight", "dy", dy, {x.shape[0], dw.shape[0]});
  check_shape("linear_backward_weight", "dweight", dw, dw.shape);
  if (!rank_update(g, geo, x, dy, dw, p, accumulate))
    conv_weight_grad(g, geo, dy.view, x.view, dw.view, conv_options(p, "linear_backward_weight", accumulate));
  if (db.view.buffer) {
    check_shape("linear_backward_weight", "dbias", db, {dw.shape[0]});
    bias_grad(g, geo.batch, geo.small_c, 1, dy.view, db.view, accumulate, "linear_backward_bias");
  }
}

std::vector<double> linear_forward_reference(const std::vector<double>& x, const Shape& xs,
                                             const std::vector<double>& w, const Shape& ws,
                                             const std::vector<double>& bias, Activation a) {
  std::vector<double> y(std::size_t{xs[0]} * ws[0]);
  for (std::uint32_t b = 0; b < xs[0]; ++b)
    for (std::uint32_t o = 0; o < ws[0]; ++o) {
      double s = bias.empty() ? 0.0 : bias[o];
      for (std::uint32_t i = 0; i < xs[1]; ++i) s += x[std::size_t{b} * xs[1] + i] * w[std::size_t{o} * ws[1] + i];
      y[std::size_t{b} * ws[0] + o] = activation_reference(a, s);
    }
  return y;
}

std::vector<double> linear_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                   const std::vector<double>& w, const Shape& ws) {
  std::vector<double> dx(numel(xs), 0.0);
  for (std::uint32_t b = 0; b < xs[0]; ++b)
    for (std::uint32_t o = 0; o < ws[0]; ++o)
      for (std::uint32_t i = 0; i < xs[1]; ++i)
        dx[std::size_t{b} * xs[1] + i] += dy[std::size_t{b} * ws[0] + o] * w[std::size_t{o} * ws[1] + i];
  return dx;
}

std::vector<double> linear_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                     const std::vector<double>& dy, const Shape& ws) {
  std::vector<double> dw(numel(ws), 0.0);
  for (std::uint32_t b = 0; b < xs[0]; ++b)
    for (std::uint32_t o = 0; o < ws[0]; ++o)
      for (std::uint32_t i = 0; i < xs[1]; ++i)
        dw[std::size_t{o} * ws[1] + i] += dy[std::size_t{b} * ws[0] + o] * x[std::size_t{b} * xs[1] + i];
  return dw;
}

}  // namespace ptn::nn
