#version 450
#extension GL_GOOGLE_include_directive : require
// db[c] (+)= sum_{b, s} dy[b][c][s], for the tensor described as the small side of
// ConvPush (batch, small_c, small_d/h/w). One workgroup per channel: invocation t
// sums elements t, t + G, ... (G = workgroup size), then a tree through shared
// memory adds the partial sums, in an order fixed by G, so results are
// deterministic and no invocation loops more than (batch * positions) / G times
// (lavapipe stops any invocation's loops after 65535 iterations).
#include "kernel.glsl"
#include "conv_common.glsl"

layout(binding = 0) readonly buffer Dy { float dy[]; };
layout(binding = 1) buffer Db { float db[]; };

layout(constant_id = 3) const uint kSlots = 64;  // = workgroup size, a power of two
shared float partial[kSlots];

void main() {
  const uint c = PTN_GROUP_ID.x, t = gl_LocalInvocationID.x, S = conv_small_size(), n = pc.p.batch * S;
  float acc = 0.0;
  for (uint i = t; i < n; i += kSlots) acc += dy[((i / S) * pc.p.small_c + c) * S + i % S];
  partial[t] = acc;
  barrier();
  for (uint half_size = kSlots / 2; half_size > 0; half_size /= 2) {
    if (t < half_size) partial[t] += partial[t + half_size];
    barrier();
  }
  if (t == 0) db[c] = (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? db[c] + partial[0] : partial[0];
}
