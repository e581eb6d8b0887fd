#version 450
#extension GL_GOOGLE_include_directive : require
// dW[o][i] (+)= sum_b dy[b][o] * x[b][i]: linear's weight gradient as a rank update over
// at most kLinearBackwardWeightBatch batch entries, for short batches (the paper's 6),
// where a GEMM with k = 6 spends its time on storing dW, not on FMAs (3 GFLOP/s on lavapipe).
// A workgroup owns kRows rows of dW and `runs` runs of (workgroup size) vec4 along them:
// each invocation loads its rows' dy once, then per run loads one vec4 of x per batch entry
// (rgba32f texels where they fit) and stores kRows vec4; the lanes store consecutive vec4
// of a row, whole cache lines. Each dW element is one invocation's sum in batch order.
#include "kernel.glsl"
#include "linear_backward_weight.h"
#include "inputs.glsl"

PTN_PUSH(LinearBackwardWeightPush)
layout(binding = 0) readonly buffer Dy { float dy[]; };
PTN_INPUT_A(1, x);
layout(binding = 2) buffer Dw { vec4 dw[]; };

layout(constant_id = 3) const uint kRows = 8;
const uint kBatch = kLinearBackwardWeightBatch;

void main() {
  const uint M = pc.p.out_features, Q = pc.p.in_quads, B = pc.p.batch, W = gl_WorkGroupSize.x;
  const uint o0 = PTN_GROUP_ID.y * kRows;
  // The batch loops run to the constant kBatch, selecting zero past B, so that the arrays
  // are indexed by constants (registers, not memory). Loaded once, before the runs: each
  // load is a loop over the lanes on llvmpipe, which loads once for all lanes only at
  // indices built from constants and push constants alone (fc1 with these loads in the run
  // loop: 27.3 ms; here: 20.4).
  float a[kRows][kBatch];
  for (uint r = 0; r < kRows; ++r)
    for (uint b = 0; b < kBatch; ++b)
      a[r][b] = b < B ? dy[(pc.p.batch_begin + b) * M + min(o0 + r, M - 1)] : 0.0;
  for (uint t = 0; t < pc.p.runs; ++t) {
    const uint first = (PTN_GROUP_ID.x * pc.p.runs + t) * W;
    if (first >= Q) break;
    const uint c = first + gl_LocalInvocationID.x;
    vec4 xv[kBatch];
    for (uint b = 0; b < kBatch; ++b)
      xv[b] = b < B ? PTN_READ_A4(x, (pc.p.batch_begin + min(b, B - 1)) * Q + min(c, Q - 1)) : vec4(0.0);
    if (c < Q) {
      for (uint r = 0; r < kRows; ++r) {
        if (o0 + r >= M) break;
        vec4 acc = vec4(0.0);
        for (uint b = 0; b < kBatch; ++b) acc = fma(vec4(a[r][b]), xv[b], acc);
        const uint i = (o0 + r) * Q + c;
        dw[i] = pc.p.accumulate != 0 ? dw[i] + acc : acc;
      }
    }
  }
}
