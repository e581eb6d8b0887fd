#version 450
#extension GL_GOOGLE_include_directive : require
// db[c] (+)= sum_{b, s} dy[b][c][s], for the tensor described as the small side of
// ConvPush (batch, small_c, small_d/h/w). One invocation per channel, summing in a
// fixed order, so the result is deterministic.
#include "kernel.glsl"
#include "conv_common.glsl"

layout(binding = 0) readonly buffer Dy { float dy[]; };
layout(binding = 1) buffer Db { float db[]; };

void main() {
  const uint c = PTN_GLOBAL_ID.x, S = conv_small_size();
  if (c >= pc.p.small_c) return;
  float acc = 0.0;
  for (uint b = 0; b < pc.p.batch; ++b) {
    const uint base = (b * pc.p.small_c + c) * S;
    for (uint s = 0; s < S; ++s) acc += dy[base + s];
  }
  db[c] = (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? db[c] + acc : acc;
}
