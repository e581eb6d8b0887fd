// conv_transpose3d: PyTorch ConvTranspose3d. x [B, IC, D, H, W], weight
// [IC, OC, KD, KH, KW], bias [OC], y [B, OC, OD, OH, OW] with
// OD = (D - 1) stride - 2 pad + KD + output_pad. Built on the convolution GEMM
// kernels (conv_gemm.h); backward to input, weight and bias.
//
// Shaders per direction, launched from nn/conv_transpose3d.cpp through nn/conv_gemm.cpp:
//   forward          conv_col.comp into a column buffer, then conv_col2im.comp, which
//                    adds the taps, bias and activation (conv_scatter); a 1x1x1 kernel
//                    of stride 1, no pad, bias or activation: conv_col.comp alone
//                    (CONV_FLAG_DIRECT)
//   backward-data    conv_gather.comp (conv_gather)
//   backward-weight  conv_weight_grad.comp (conv_weight_grad), small = x, large = dy
//   bias gradient    bias_grad.comp (bias_grad) over dy
//   activation'      activation_backward.comp, run by the caller on dy (nn/activation.h)
// The GEMM shaders include shaders/gemm.glsl, conv_common.glsl and inputs.glsl; each is
// built as <name>, <name>_texel and <name>_texel4 (nn/CMakeLists.txt), conv_col2im as
// <name> and <name>_texel, chosen by conv_gemm.cpp from the device and the views. GEMM
// variant (resolve_variant): tiled on GPUs; on CPU devices lanes, or columns where M is
// below 32 (M: OC x KD x KH x KW forward, IC backward-data and weight).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"

namespace ptn::nn {

struct ConvTranspose3dParams {
  Dims3 stride{1, 1, 1}, padding{0, 0, 0}, output_padding{0, 0, 0};  // (d, h, w)
  Activation activation = Activation::None;                          // of the forward output
  GemmVariant variant = GemmVariant::Auto;
};

Shape conv_transpose3d_output_shape(const Shape& x, const Shape& weight, const ConvTranspose3dParams& p);

// y = act(conv_transpose(x, weight) + bias); bias may be an empty TensorView.
void conv_transpose3d_forward(rt::Graph& g, const TensorView& x, const TensorView& weight, const TensorView& bias,
                              const TensorView& y, const ConvTranspose3dParams& p);
// dx for dy (dy already multiplied by the activation's derivative).
void conv_transpose3d_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& weight, const TensorView& dx,
                                    const ConvTranspose3dParams& p);
// dweight (+)= weight gradient; dbias (+)= sum of dy over batch and positions (if not empty).
void conv_transpose3d_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy,
                                      const TensorView& dweight, const TensorView& dbias,
                                      const ConvTranspose3dParams& p, bool accumulate = false);

// CPU references in double precision, from the definition (a scatter of every input).
std::vector<double> conv_transpose3d_forward_reference(const std::vector<double>& x, const Shape& xs,
                                                       const std::vector<double>& w, const Shape& ws,
                                                       const std::vector<double>& bias, const ConvTranspose3dParams& p);
std::vector<double> conv_transpose3d_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                             const std::vector<double>& w, const Shape& ws,
                                                             const ConvTranspose3dParams& p);
std::vector<double> conv_transpose3d_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                               const std::vector<double>& dy, const Shape& ws,
                                                               const ConvTranspose3dParams& p);

}  // namespace ptn::nn
