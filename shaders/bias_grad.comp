#version 450
#extension GL_GOOGLE_include_directive : require
// db[c] (+)= sum_{b, s} dy[b][c][s], for the tensor described as the small side of
// ConvPush (batch, small_c, small_d/h/w). Two modes, by kSlots:
// - kSlots > 1 (long sums, convolutions): one workgroup per channel; invocation t
//   sums elements t, t + G, ... (G = kSlots), then a tree through shared memory adds
//   the partial sums in an order fixed by G, so results are deterministic and no
//   invocation loops more than (batch * positions) / G times (lavapipe stops any
//   invocation's loops after 65535 iterations).
// - kSlots = 1 (short sums, linear layers: batch * 1 position): one invocation per
//   channel sums in order; a workgroup per channel would cost lavapipe's per-workgroup
//   overhead thousands of times for a handful of additions.
#include "kernel.glsl"
#include "conv_common.glsl"

layout(binding = 0) readonly buffer Dy { float dy[]; };
layout(binding = 1) buffer Db { float db[]; };

layout(constant_id = 3) const uint kSlots = 64;  // invocations per channel, a power of two
shared float partial[kSlots];

float element(uint c, uint i) {
  const uint S = conv_small_size();
  return dy[((i / S) * pc.p.small_c + c) * S + i % S];
}

void store(uint c, float sum) { db[c] = (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? db[c] + sum : sum; }

void main() {
  const uint n = pc.p.batch * conv_small_size();
  if (kSlots == 1) {
    const uint c = PTN_GLOBAL_ID.x;
    if (c >= pc.p.small_c) return;
    float acc = 0.0;
    for (uint i = 0; i < n; ++i) acc += element(c, i);
    store(c, acc);
    return;
  }
  const uint c = PTN_GROUP_ID.x, t = gl_LocalInvocationID.x;
  float acc = 0.0;
  for (uint i = t; i < n; i += kSlots) acc += element(c, i);
  partial[t] = acc;
  barrier();
  for (uint half_size = kSlots / 2; half_size > 0; half_size /= 2) {
    if (t < half_size) partial[t] += partial[t + half_size];
    barrier();
  }
  if (t == 0) store(c, partial[0]);
}
