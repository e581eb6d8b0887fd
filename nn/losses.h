// losses: PTN's squared-error losses as coded in the original (sums of squares,
// halved), each with its gradient and a deterministic loss value (losses.comp, then
// reduce_sum of the per-element terms):
//   projection  weight / (2 B K) * sum_{b,k,pixel} (P[b,k] - S[b, views[k]])^2
//   volume      weight / (2 B)   * sum_{b,voxel}   (V_hat[b] - V[b])^2
#pragma once

#include <cstdint>
#include <span>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct LossOptions {
  float weight = 1.0f;      // lambda_proj or lambda_vol
  bool accumulate = false;  // grad += d loss / d pred (PTN-Comb's volume gets both losses' gradients)
};

// Adds the launches for the projection loss of pred [B, K, H, W] against masks
// [B, V, H, W], read in place through views (K uints, each < V: which stored view
// projection k is compared with). Writes d loss / d pred into grad [B, K, H, W] and
// the loss into the first float of `loss`. An index >= V makes the loss NaN.
void projection_loss(rt::Graph& graph, const TensorView& pred, const TensorView& masks, rt::BufferView views,
                     const TensorView& grad, rt::BufferView loss, const LossOptions& options = {});

// Adds the launches for the volume loss of pred [B, ...] against target (same shape).
void volume_loss(rt::Graph& graph, const TensorView& pred, const TensorView& target, const TensorView& grad,
                 rt::BufferView loss, const LossOptions& options = {});

// CPU references in double: return the loss and write d loss / d pred into grad.
double projection_loss_reference(std::span<const double> pred, const Shape& pred_shape, std::span<const float> masks,
                                 const Shape& masks_shape, std::span<const std::uint32_t> views, double weight,
                                 std::span<double> grad);
double volume_loss_reference(std::span<const double> pred, std::uint32_t batch, std::span<const float> target,
                             double weight, std::span<double> grad);

}  // namespace ptn::nn
