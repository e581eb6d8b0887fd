#version 450
#extension GL_GOOGLE_include_directive : require
// y = 2 x, x read as rgba32f texels, y stored as rgba32f texels (BM_Stream).
#include "kernel.glsl"
PTN_PUSH_NONE
layout(binding = 0, rgba32f) uniform readonly imageBuffer x;
layout(binding = 1, rgba32f) uniform writeonly imageBuffer y;
void main() {
  const uint i = PTN_GLOBAL_ID.x;
    imageStore(y, int(i), 2.0 * imageLoad(x, int(i)));
}
