// linear: PyTorch Linear, y = act(x W^T + b). x [B, IN], weight [OUT, IN], bias
// [OUT], y [B, OUT]. A 1x1 convolution with one position on the convolution GEMM
// kernels: at batch 6 each workgroup owns 8 batch columns and 8 x (lanes) output
// rows, so the skinny 6 x 16384 x 1024 shape reads every weight once.
//
// Shaders per direction, launched from nn/linear.cpp (the GEMMs through nn/conv_gemm.cpp):
//   forward          conv_gather.comp (conv_gather), bias and activation fused
//   backward-data    conv_col.comp with CONV_FLAG_DIRECT (conv_scatter's 1x1 path: no
//                    column buffer, no conv_col2im)
//   backward-weight  batch <= 16, IN a multiple of 4 and x, dweight 16-byte aligned:
//                    linear_backward_weight.comp (builds linear_backward_weight and
//                    _texel4, launched in linear.cpp); otherwise conv_weight_grad.comp
//   bias gradient    bias_grad.comp (bias_grad)
//   activation'      activation_backward.comp, run by the caller on dy (nn/activation.h)
// The GEMM shaders include shaders/gemm.glsl, conv_common.glsl and inputs.glsl, each built
// as <name>, <name>_texel and <name>_texel4 (nn/CMakeLists.txt). GEMM variant
// (resolve_variant): tiled on GPUs; on CPU devices lanes, or columns where M is below 32
// (M: OUT forward and weight, IN backward-data).
#pragma once

#include <vector>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"

namespace ptn::nn {

struct LinearParams {
  Activation activation = Activation::None;
  GemmVariant variant = GemmVariant::Auto;
};

void linear_forward(rt::Graph& g, const TensorView& x, const TensorView& weight, const TensorView& bias,
                    const TensorView& y, const LinearParams& p = {});
// dx (+)= dy W (dy already multiplied by the activation's derivative); accumulate adds,
// where an input feeds several layers.
void linear_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& weight, const TensorView& dx,
                          const LinearParams& p = {}, bool accumulate = false);
// dweight (+)= dy^T x; dbias (+)= sum of dy over the batch (if not empty).
void linear_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy, const TensorView& dweight,
                            const TensorView& dbias, const LinearParams& p = {}, bool accumulate = false);

// CPU references in double precision.
std::vector<double> linear_forward_reference(const std::vector<double>& x, const Shape& xs,
                                             const std::vector<double>& w, const Shape& ws,
                                             const std::vector<double>& bias, Activation a);
std::vector<double> linear_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                   const std::vector<double>& w, const Shape& ws);
std::vector<double> linear_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                     const std::vector<double>& dy, const Shape& ws);

}  // namespace ptn::nn
