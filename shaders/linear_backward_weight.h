// Push constants of linear_backward_weight.comp.
#ifndef PTN_LINEAR_BACKWARD_WEIGHT_H
#define PTN_LINEAR_BACKWARD_WEIGHT_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct LinearBackwardWeightPush {
  uint batch_begin;   // the batch entries [batch_begin, batch_begin + batch) this dispatch adds
  uint batch;         // at most kLinearBackwardWeightBatch
  uint out_features;  // rows of dW
  uint in_quads;      // columns of dW / 4
  uint runs;          // runs of (workgroup size) vec4 per row that a workgroup stores
  uint accumulate;    // 1: dW += dy^T x, 0: dW = dy^T x
};
PTN_SHADER_NAMESPACE_END
#define kLinearBackwardWeightBatch 8u
#endif
