#version 450
#extension GL_GOOGLE_include_directive : require
// 1024 vec4 loads per lane at scattered (non-uniform) indices of an rgba32f imageBuffer (BM_Load).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0, rgba32f) uniform readonly imageBuffer a;
layout(binding = 1) writeonly buffer O { float o[]; };
void main() {
  const uint lane = gl_LocalInvocationID.x, g = gl_WorkGroupID.x;
  vec4 acc = vec4(0.0);
  for (uint k = 0; k < 1024u; ++k) acc += imageLoad(a, int((k * 8u + lane * 37u + g) & 4095u));
  o[g * gl_WorkGroupSize.x + lane] = acc.x + acc.y + acc.z + acc.w;
}
