#version 450
#extension GL_GOOGLE_include_directive : require
// y = 2 x, x read as rgba32f texels, y stored as r32f texels, four per vec4 (BM_Stream).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0, rgba32f) uniform readonly imageBuffer x;
layout(binding = 1, r32f) uniform writeonly imageBuffer y;
void main() {
  const uint i = PTN_GLOBAL_ID.x;
  const vec4 v = 2.0 * imageLoad(x, int(i));
  for (int c = 0; c < 4; ++c) imageStore(y, int(4 * i + c), vec4(v[c]));
}
