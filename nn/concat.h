// concat: concatenation of row-major matrices along the feature axis, x1 [B, A] and
// x2 [B, C] -> y [B, A + C], y[b] = (x1[b], x2[b]) (concat_forward.comp), and its backward,
// dx1 = dy[:, :A], dx2 = dy[:, A:] (concat_backward.comp, one launch per gradient).
#pragma once

#include <cstdint>
#include <span>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Adds a launch writing y = [x1 | x2]; x1 [B, A], x2 [B, C], y [B, A + C], y disjoint from both.
void concat_forward(rt::Graph& graph, const TensorView& x1, const TensorView& x2, const TensorView& y);

// Adds launches writing dx1 (+)= dy[:, :A] and dx2 (+)= dy[:, A:] (+= where accumulate1 /
// accumulate2: in an unrolled recurrence one input's gradient sums over the steps). An empty
// dx (buffer == nullptr) is not computed, its shape unused; A and C come from the other's.
void concat_backward(rt::Graph& graph, const TensorView& dy, const TensorView& dx1, const TensorView& dx2,
                     bool accumulate1 = false, bool accumulate2 = false);

// CPU references in double for `batch` rows: y = [x1 | x2], and dx1, dx2 (their sizes give A and C).
void concat_forward_reference(std::span<const double> x1, std::span<const double> x2, std::uint32_t batch,
                              std::span<double> y);
void concat_backward_reference(std::span<const double> dy, std::uint32_t batch, std::span<double> dx1,
                               std::span<double> dx2);

}  // namespace ptn::nn
