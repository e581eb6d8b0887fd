// bilinear: PyTorch Bilinear, y[b][o] = act(sum_ij W[o][i][j] x1[b][i] x2[b][j] + bias[o]).
// x1 [B, I], x2 [B, J], weight [O, I, J], bias [O], y [B, O]: the rotator of encoder
// pre-training (docs/ptn-reference section 6). linear's GEMM over the outer product
// z[b][i*J + j] = x1[b][i] x2[b][j] (nn/outer_product.h), W being [O, I*J] in memory.
// z and dz live in Graph::scratch buffers; the backward computes z again (B*I*J floats,
// a small part of the GEMM's cost) so that callers keep nothing between the two passes.
//
// Shaders per direction, launched from nn/bilinear.cpp through nn/outer_product.cpp and
// nn/linear.cpp (whose header lists the GEMM shaders and their builds):
//   forward          outer_product_forward.comp into z, then linear forward
//                    (conv_gather.comp)
//   backward-data    linear backward-data into dz (conv_col.comp, CONV_FLAG_DIRECT), then
//                    outer_product_backward.comp into dx1 and dx2
//   backward-weight  outer_product_forward.comp again, then linear backward-weight
//                    (linear_backward_weight.comp or conv_weight_grad.comp)
//   bias gradient    bias_grad.comp, inside linear backward-weight or alone without dweight
#pragma once

#include <vector>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"

namespace ptn::nn {

struct BilinearParams {
  Activation activation = Activation::None;  // fused into the forward
  GemmVariant variant = GemmVariant::Auto;
};

// Adds the launches writing y; bias may be an empty view.
void bilinear_forward(rt::Graph& g, const TensorView& x1, const TensorView& x2, const TensorView& weight,
                      const TensorView& bias, const TensorView& y, const BilinearParams& p = {});

// The gradients bilinear_backward writes, each an empty view when not wanted, and whether
// each adds to what its buffer holds (the rotator's shared weights sum over steps).
struct BilinearGrads {
  TensorView dx1, dx2, dweight, dbias;
  bool accumulate_dx1 = false, accumulate_dx2 = false;
  bool accumulate_weight = false;  // dweight and dbias
};

// dx1, dx2, dweight, dbias from dy, dy already multiplied by the activation's derivative.
void bilinear_backward(rt::Graph& g, const TensorView& x1, const TensorView& x2, const TensorView& weight,
                       const TensorView& dy, const BilinearGrads& grads, const BilinearParams& p = {});

// CPU references in double precision, straight from the definition (no outer product).
std::vector<double> bilinear_forward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                               const std::vector<double>& w, const Shape& ws,
                                               const std::vector<double>& bias, Activation a);
struct BilinearReferenceGrads {
  std::vector<double> dx1, dx2, dweight, dbias;
};
BilinearReferenceGrads bilinear_backward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                                   const std::vector<double>& w, const Shape& ws,
                                                   const std::vector<double>& dy);

}  // namespace ptn::nn
