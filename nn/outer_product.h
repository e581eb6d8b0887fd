// outer_product: the batched outer product z[b][i*J + j] = x1[b][i] * x2[b][j] of x1 [B, I]
// and x2 [B, J] into z [B, I*J], and its backward (outer_product_forward.comp,
// outer_product_backward.comp). Bilinear runs linear's GEMM over z (nn/bilinear.h).
#pragma once

#include <vector>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Adds a launch writing z = x1 (outer) x2 per batch entry; z is disjoint from x1 and x2.
void outer_product_forward(rt::Graph& graph, const TensorView& x1, const TensorView& x2, const TensorView& z);

// Which gradients add to what their buffers hold instead of overwriting it.
struct OuterProductAccumulate {
  bool dx1 = false, dx2 = false;
};

// Adds a launch per wanted gradient: dx1[b][i] (+)= sum_j dz[b][i*J + j] x2[b][j] and
// dx2[b][j] (+)= sum_i dz[b][i*J + j] x1[b][i]. Either may be an empty view (not wanted);
// both are disjoint from each other and from the inputs.
void outer_product_backward(rt::Graph& graph, const TensorView& dz, const TensorView& x1, const TensorView& x2,
                            const TensorView& dx1, const TensorView& dx2, OuterProductAccumulate accumulate = {});

// CPU references in double precision; x1 is [B, I] and x2 [B, J] with B = batch.
std::vector<double> outer_product_forward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                                    std::uint32_t batch);
struct OuterProductReferenceGrads {
  std::vector<double> dx1, dx2;
};
OuterProductReferenceGrads outer_product_backward_reference(const std::vector<double>& dz,
                                                            const std::vector<double>& x1,
                                                            const std::vector<double>& x2, std::uint32_t batch);

}  // namespace ptn::nn
