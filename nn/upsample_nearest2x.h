// upsample_nearest2x: PyTorch nn.Upsample(scale_factor=2, mode="nearest") of NCHW tensors,
// x [B, C, H, W] -> y [B, C, 2H, 2W], y[b][c][i][j] = x[b][c][i / 2][j / 2], and its
// backward, the sum of dy over each 2x2 block (upsample_nearest2x_forward.comp, _backward.comp).
#pragma once

#include <span>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// y's shape for x's: [B, C, 2H, 2W].
Shape upsample_nearest2x_shape(const Shape& x);

// Adds a launch writing y = upsample(x); x is [B, C, H, W], y [B, C, 2H, 2W], disjoint.
void upsample_nearest2x_forward(rt::Graph& graph, const TensorView& x, const TensorView& y);

// Adds a launch writing dx (+)= the sum of dy over the 2x2 block each x was copied to;
// dx is [B, C, H, W], dy [B, C, 2H, 2W], disjoint.
void upsample_nearest2x_backward(rt::Graph& graph, const TensorView& dy, const TensorView& dx, bool accumulate = false);

// CPU references in double; xs is x's shape, y and dy have upsample_nearest2x_shape(xs).
void upsample_nearest2x_forward_reference(std::span<const double> x, const Shape& xs, std::span<double> y);
void upsample_nearest2x_backward_reference(std::span<const double> dy, const Shape& xs, std::span<double> dx);

}  // namespace ptn::nn
