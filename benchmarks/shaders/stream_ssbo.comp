#version 450
#extension GL_GOOGLE_include_directive : require
// y = 2 x over vec4s from and to storage buffers (BM_Stream).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0) readonly buffer X { vec4 x[]; };
layout(binding = 1) writeonly buffer Y { vec4 y[]; };
void main() {
  const uint i = PTN_GLOBAL_ID.x;
  y[i] = 2.0 * x[i];
}
