// conv_transpose3d: PyTorch ConvTranspose3d. x [B, IC, D, H, W], weight
// [IC, OC, KD, KH, KW], bias [OC], y [B, OC, OD, OH, OW] with
// OD = (D - 1) stride - 2 pad + KD + output_pad. Built on the convolution GEMM
// kernels (conv_gemm.h); backward to input, weight and bias.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nn/conv_gemm.h"
#include "nn/tensor.h"

namespace ptn::nn {

struct ConvTranspose3dParams {
  Dims3 stride{1, 1, 1}, padding{0, 0, 0}, output_padding{0, 0, 0};  // (d, h, w)
  Activation activation = Activation::None;                // of the forward output
  GemmVariant variant = GemmVariant::Auto;
};

Shape conv_transpose3d_output_shape(const Shape& x, const Shape& weight, const ConvTranspose3dParams& p);

// y = act(conv_transpose(x, weight) + bias); bias may be an empty TensorView.
void conv_transpose3d_forward(rt::Graph& g, const TensorView& x, const TensorView& weight, const TensorView& bias,
                              const TensorView& y, const ConvTranspose3dParams& p);
// dx for dy (dy already multiplied by the activation's derivative).
void conv_transpose3d_backward_data(rt::Graph& g, const TensorView& dy, const TensorView& weight,
                                    const TensorView& dx, const ConvTranspose3dParams& p);
// dweight (+)= weight gradient; dbias (+)= sum of dy over batch and positions (if not empty).
void conv_transpose3d_backward_weight(rt::Graph& g, const TensorView& x, const TensorView& dy,
                                      const TensorView& dweight, const TensorView& dbias,
                                      const ConvTranspose3dParams& p, bool accumulate = false);

// CPU references in double precision, from the definition (a scatter of every input).
std::vector<double> conv_transpose3d_forward_reference(const std::vector<double>& x, const Shape& xs,
                                                       const std::vector<double>& w, const Shape& ws,
                                                       const std::vector<double>& bias,
                                                       const ConvTranspose3dParams& p);
std::vector<double> conv_transpose3d_backward_data_reference(const std::vector<double>& dy, const Shape& xs,
                                                             const std::vector<double>& w, const Shape& ws,
                                                             const ConvTranspose3dParams& p);
std::vector<double> conv_transpose3d_backward_weight_reference(const std::vector<double>& x, const Shape& xs,
                                                               const std::vector<double>& dy, const Shape& ws,
                                                               const ConvTranspose3dParams& p);

}  // namespace ptn::nn
