// iou: intersection over union per instance at a threshold (iou.comp), from integer
// counts, so exact and deterministic. An instance whose prediction and ground truth
// are both empty (union 0) has IoU 1.
#pragma once

#include <cstdint>
#include <span>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Adds the launch comparing pred [N, ...] (probabilities; occupied where > threshold)
// with truth of the same shape (0/1; occupied where > 0.5). Writes out [N] and, into
// counts (2N uints), each instance's (intersection, union), for a dataset-wide IoU.
void iou(rt::Graph& graph, const TensorView& pred, const TensorView& truth, const TensorView& out,
         rt::BufferView counts, float threshold = 0.5f);

// CPU reference: writes iou (N values, in double) and counts (2N) from the same rule.
void iou_reference(std::span<const float> pred, std::span<const float> truth, std::uint32_t instances, float threshold,
                   std::span<double> iou, std::span<std::uint32_t> counts);

}  // namespace ptn::nn
