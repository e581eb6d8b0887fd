#version 450
#extension GL_GOOGLE_include_directive : require
// dx1 or dx2 of the outer product from dz (outer_product.h): invocation (p, b) sums
// float p of entry b over the other factor's `terms` floats, in order (deterministic).
#include "kernel.glsl"
#include "outer_product.h"

layout(constant_id = 3) const bool kAccumulate = false;
PTN_PUSH(OuterProductBackwardPush)
layout(binding = 0) readonly buffer Dz { float dz[]; };
layout(binding = 1) readonly buffer Other { float other[]; };
layout(binding = 2) buffer Dx { float dx[]; };  // read only with kAccumulate

void main() {
  const uint p = PTN_GLOBAL_ID.x, b = PTN_GROUP_ID.y;
  if (p >= pc.p.count) return;
  const uint at = b * pc.p.count * pc.p.terms + p * pc.p.stride_p;
  float s = 0.0;
  for (uint q = 0u; q < pc.p.terms; ++q) s += dz[at + q * pc.p.stride_q] * other[b * pc.p.terms + q];
  const uint i = b * pc.p.count + p;
  dx[i] = kAccumulate ? dx[i] + s : s;
}
