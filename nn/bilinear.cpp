#include "nn/bilinear.h"

#include <string>

#include "nn/activation.h"
#include "nn/linear.h"
#include "nn/outer_product.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

struct BilinearDims {
  std::uint32_t batch, in1, in2, out;  // B, I, J, O
  Shape z() const { return {batch, in1 * in2}; }
  Shape flat_weight() const { return {out, in1 * in2}; }
};

BilinearDims dims(const char* op, const TensorView& x1, const TensorView& x2, const TensorView& w) {
  const Shape &a = x1.shape, &b = x2.shape, &ws = w.shape;
  if (ws.size() != 3) throw rt::Error(std::string(op) + ": weight has shape " + to_string(ws) + ", expected [O, I, J]");
  if (a.size() != 2 || a[1] != ws[1])
    throw rt::Error(std::string(op) + ": x1 has shape " + to_string(a) + ", expected [B, " + std::to_string(ws[1]) +
                    "] for weight " + to_string(ws));
  if (b != Shape{a[0], ws[2]})
    throw rt::Error(std::string(op) + ": x2 has shape " + to_string(b) + ", expected " + to_string({a[0], ws[2]}) +
                    " for x1 " + to_string(a) + " and weight " + to_string(ws));
  if (std::uint64_t{ws[1]} * ws[2] > UINT32_MAX)
    throw rt::Error(std::string(op) + ": I*J of weight " + to_string(ws) + " exceeds 2^32-1");
  check_shape(op, "weight", w, ws);
  return {a[0], a[1], b[1], ws[0]};
}

TensorView flat(const TensorView& w, const BilinearDims& d) { return {w.view, d.flat_weight()}; }

}  // namespace

void bilinear_forward(rt::Graph& g, const TensorView& x1, const TensorView& x2, const TensorView& w,
                      const TensorView& bias, const TensorView& y, const BilinearParams& p) {
  const char* op = "bilinear_forward";
  const BilinearDims d = dims(op, x1, x2, w);
  check_shape(op, "y", y, {d.batch, d.out});
  if (bias.view.buffer) check_shape(op, "bias", bias, {d.out});
  const TensorView z{g.scratch(numel(d.z()) * sizeof(float), "bilinear z"), d.z()};
  outer_product_forward(g, x1, x2, z);
  linear_forward(g, z, flat(w, d), bias, y, {p.activation, p.variant});
}

void bilinear_backward(rt::Graph& g, const TensorView& x1, const TensorView& x2, const TensorView& w,
                       const TensorView& dy, const BilinearGrads& grads, const BilinearParams& p) {
  const char* op = "bilinear_backward";
  const BilinearDims d = dims(op, x1, x2, w);
  check_shape(op, "dy", dy, {d.batch, d.out});
  const bool want_dx = grads.dx1.view.buffer || grads.dx2.view.buffer;
  if (grads.dx1.view.buffer) check_shape(op, "dx1", grads.dx1, x1.shape);
  if (grads.dx2.view.buffer) check_shape(op, "dx2", grads.dx2, x2.shape);
  if (grads.dweight.view.buffer) check_shape(op, "dweight", grads.dweight, w.shape);
  if (grads.dbias.view.buffer) check_shape(op, "dbias", grads.dbias, {d.out});
  const LinearParams lp{Activation::None, p.variant};
  if (grads.dweight.view.buffer) {
    const TensorView z{g.scratch(numel(d.z()) * sizeof(float), "bilinear z"), d.z()};
    outer_product_forward(g, x1, x2, z);
    linear_backward_weight(g, z, dy, flat(grads.dweight, d), grads.dbias, lp, grads.accumulate_weight);
  } else if (grads.dbias.view.buffer) {
    bias_grad(g, d.batch, d.out, 1, dy.view, grads.dbias.view, grads.accumulate_weight, "bilinear_backward_bias");
  }
  if (want_dx) {
    const TensorView dz{g.scratch(numel(d.z()) * sizeof(float), "bilinear dz"), d.z()};
    linear_backward_data(g, dy, flat(w, d), dz, lp);
    outer_product_backward(g, dz, x1, x2, grads.dx1, grads.dx2, {grads.accumulate_dx1, grads.accumulate_dx2});
  }
}

std::vector<double> bilinear_forward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                               const std::vector<double>& w, const Shape& ws,
                                               const std::vector<double>& bias, Activation a) {
  const std::size_t O = ws[0], I = ws[1], J = ws[2], B = x1.size() / I;
  std::vector<double> y(B * O);
  for (std::size_t b = 0; b < B; ++b)
    for (std::size_t o = 0; o < O; ++o) {
      double s = bias.empty() ? 0.0 : bias[o];
      for (std::size_t i = 0; i < I; ++i)
        for (std::size_t j = 0; j < J; ++j) s += w[(o * I + i) * J + j] * x1[b * I + i] * x2[b * J + j];
      y[b * O + o] = activation_reference(a, s);
    }
  return y;
}

BilinearReferenceGrads bilinear_backward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                                   const std::vector<double>& w, const Shape& ws,
                                                   const std::vector<double>& dy) {
  const std::size_t O = ws[0], I = ws[1], J = ws[2], B = x1.size() / I;
  BilinearReferenceGrads g{std::vector<double>(x1.size(), 0.0), std::vector<double>(x2.size(), 0.0),
                           std::vector<double>(w.size(), 0.0), std::vector<double>(O, 0.0)};
  for (std::size_t b = 0; b < B; ++b)
    for (std::size_t o = 0; o < O; ++o) {
      const double d = dy[b * O + o];
      g.dbias[o] += d;
      for (std::size_t i = 0; i < I; ++i)
        for (std::size_t j = 0; j < J; ++j) {
          const std::size_t k = (o * I + i) * J + j;
          g.dweight[k] += d * x1[b * I + i] * x2[b * J + j];
          g.dx1[b * I + i] += d * w[k] * x2[b * J + j];
          g.dx2[b * J + j] += d * w[k] * x1[b * I + i];
        }
    }
  return g;
}

}  // namespace ptn::nn
