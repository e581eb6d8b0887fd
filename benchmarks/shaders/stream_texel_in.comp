#version 450
#extension GL_GOOGLE_include_directive : require
// y = 2 x, x read as rgba32f texels, y stored to a storage buffer (BM_Stream).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0, rgba32f) uniform readonly imageBuffer x;
layout(binding = 1) writeonly buffer Y { vec4 y[]; };
void main() {
  const uint i = PTN_GLOBAL_ID.x;
    y[i] = 2.0 * imageLoad(x, int(i));
}
