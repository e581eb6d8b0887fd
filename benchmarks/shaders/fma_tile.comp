#version 450
#extension GL_GOOGLE_include_directive : require
// FMAs from registers only (BM_FmaTile): each lane updates 8 x kCols accumulators
// 1024 times, the register tile of the GEMM kernels, without any load in the loop.
#include "kernel.glsl"
PTN_PUSH_NONE
layout(constant_id = 3) const uint kCols = 8;  // at most 16
layout(binding = 0) readonly buffer A { vec4 a[]; };
layout(binding = 1) writeonly buffer O { float o[]; };
void main() {
  const uint lane = gl_LocalInvocationID.x, g = gl_WorkGroupID.x;
  float acc[8][16];
  for (uint i = 0; i < 8; ++i)
    for (uint j = 0; j < 16; ++j) acc[i][j] = 0.0;
  const vec4 x0 = a[lane], x1 = a[lane + 8];
  float av[8] = float[8](x0.x, x0.y, x0.z, x0.w, x1.x, x1.y, x1.z, x1.w);
  for (uint k = 0; k < 1024u; ++k) {
    for (uint i = 0; i < 8; ++i) av[i] = av[i] * 0.999 + 0.001;
    for (uint i = 0; i < 8; ++i)
      for (uint j = 0; j < kCols; ++j) acc[i][j] = fma(av[i], float(j) + 0.5, acc[i][j]);
  }
  float s = 0.0;
  for (uint i = 0; i < 8; ++i)
    for (uint j = 0; j < kCols; ++j) s += acc[i][j];
  o[g * gl_WorkGroupSize.x + lane] = s;
}
