#version 450
#extension GL_GOOGLE_include_directive : require
// 1024 loads per lane at scattered (non-uniform) indices of an r32f texel buffer, 4 per vec4 (BM_Load).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0, r32f) uniform readonly imageBuffer a;
layout(binding = 1) writeonly buffer O { float o[]; };
void main() {
  const uint lane = gl_LocalInvocationID.x, g = gl_WorkGroupID.x;
  vec4 acc = vec4(0.0);
  for (uint k = 0; k < 1024u; ++k) {
    const int i = int((k * 8u + lane * 37u + g) & 4095u) * 4;
    acc += vec4(imageLoad(a, i).r, imageLoad(a, i + 1).r, imageLoad(a, i + 2).r, imageLoad(a, i + 3).r);
  }
  o[g * gl_WorkGroupSize.x + lane] = acc.x + acc.y + acc.z + acc.w;
}
