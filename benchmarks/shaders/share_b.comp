#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
// Ways for 8 lanes to get the same 8 floats, as the GEMM's B operand (BM_ShareB), 1024 times:
// kMode 0: each lane loads one from a storage buffer, subgroupBroadcast shares them;
// 1: every lane loads all 8 from a storage buffer; 2: every lane loads all 8 from an r32f
// texel buffer; 3: as 0, with subgroupShuffle.
#include "kernel.glsl"
PTN_PUSH_NONE
layout(constant_id = 3) const uint kMode = 0;
layout(binding = 0, r32f) uniform readonly imageBuffer t;
layout(binding = 1) readonly buffer A { float a[]; };
layout(binding = 2) writeonly buffer O { float o[]; };
void main() {
  const uint lane = gl_LocalInvocationID.x, g = gl_WorkGroupID.x;
  float acc[8] = float[8](0, 0, 0, 0, 0, 0, 0, 0);
  for (uint k = 0; k < 1024u; ++k) {
    const uint base = (k * 8u + g) & 16383u;
    float b[8];
    if (kMode == 0) {
      const float v = a[base + lane];
      b[0] = subgroupBroadcast(v, 0); b[1] = subgroupBroadcast(v, 1); b[2] = subgroupBroadcast(v, 2); b[3] = subgroupBroadcast(v, 3);
      b[4] = subgroupBroadcast(v, 4); b[5] = subgroupBroadcast(v, 5); b[6] = subgroupBroadcast(v, 6); b[7] = subgroupBroadcast(v, 7);
    } else if (kMode == 3) {
      const float v = a[base + lane];
      for (uint j = 0; j < 8; ++j) b[j] = subgroupShuffle(v, j);
    } else if (kMode == 1) {
      for (uint j = 0; j < 8; ++j) b[j] = a[base + j];
    } else {
      for (uint j = 0; j < 8; ++j) b[j] = imageLoad(t, int(base + j)).r;
    }
    for (uint j = 0; j < 8; ++j) acc[j] += b[j] * float(lane);
  }
  float s = 0.0;
  for (uint j = 0; j < 8; ++j) s += acc[j];
  o[g * gl_WorkGroupSize.x + lane] = s;
}
