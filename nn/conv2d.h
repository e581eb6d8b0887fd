// conv2d: PyTorch Conv2d. x [B, IC, H, W], weight [OC, IC, KH, KW], bias [OC],
// y [B, OC, OH, OW] with OH = (H + 2 pad - KH) / stride + 1. Built on the
// convolution GEMM kernels (conv_gemm.h); backward to input, weight and bias.
//
// Shaders per direction, launched from nn/conv2d.cpp through nn/conv_gemm.cpp:
//   forward          conv_gather.comp (conv_gather), bias and activation fused
//   backward-data    stride 1 and padding < kernel: conv_gather.comp with CONV_FLAG_FLIP;
//                    otherwise conv_col.comp into a column buffer, then conv_col2im.comp
//                    (conv_scatter)
//   backward-weight  conv_weight_grad.comp (conv_weight_grad)
//   bias gradient    bias_grad.comp (bias_grad)
//   activation'      activation_backward.comp, run by the caller on dy (nn/activation.h)
// The GEMM shaders include shaders/gemm.glsl, conv_common.glsl and inputs.glsl; each is
// built as <name>, <name>_texel and <name>_texel4 (nn/CMakeLists.txt), conv_col2im as
// <name> and <name>_texel, chosen by conv_gemm.cpp from the device and the views. GEMM
// variant (resolve_variant): tiled on GPUs; on CPU devices lanes, or columns where M is
// below 32 (M: OC forward and weight, IC flipped backward-data, IC x KH x KW conv_col).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"

namespace ptn::nn {

struct Conv2dParams {
  std::array<std::uint32_t, 2> stride{1, 1}, padding{0, 0};  // (h, w)
  Activation activation = Activation::None;                  // of the forward output
  GemmVariant variant = GemmVariant::Auto;
};

// y's shape for x and weight shapes.
Shape conv2d_output_shape(const Shape& x, const Shape& weight, const Conv2dParams& p);

// y = act(conv(x, weight) + bias); bias may be an empty TensorView.
void conv2d_forward(rt::Graph& g, const TensorView& x, const TensorView& weight, const TensorView& bias,
                    const TensorView& y, const Conv2dParams& p);
// dx = conv2d's input gradient for dy (dy already multiplied by the activation's derivative).
void conv2d_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& weight, const TensorView& dx,
                          const Conv2dParams& p);
// dweight (+)= weight gradient; dbias (+)= sum of dy over batch and positions (if not empty).
void conv2d_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy, const TensorView& dweight,
                            const TensorView& dbias, const Conv2dParams& p, bool accumulate = false);

// CPU references in double precision, straight from the definition.
std::vector<double> conv2d_forward_reference(const std::vector<double>& x, const Shape& xs,
                                             const std::vector<double>& w, const Shape& ws,
                                             const std::vector<double>& bias, const Conv2dParams& p);
std::vector<double> conv2d_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                   const std::vector<double>& w, const Shape& ws,
                                                   const Conv2dParams& p);
std::vector<double> conv2d_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                     const std::vector<double>& dy, const Shape& ws,
                                                     const Conv2dParams& p);

}  // namespace ptn::nn
