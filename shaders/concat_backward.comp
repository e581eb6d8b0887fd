#version 450
#extension GL_GOOGLE_include_directive : require
// dx (+)= dy's columns [offset, offset + width) (concat.h): one launch for dx1, one for dx2.
#include "kernel.glsl"
#include "concat.h"

layout(constant_id = 3) const bool kWide = false;
layout(constant_id = 4) const bool kAccumulate = false;
PTN_PUSH(ConcatBackwardPush)
layout(binding = 0) readonly buffer Dy { float dy[]; };
layout(binding = 0) readonly buffer Dy4 { vec4 dy4[]; };
layout(binding = 1) buffer Dx { float dx[]; };  // read only with kAccumulate
layout(binding = 1) buffer Dx4 { vec4 dx4[]; };

void main() {
  for (uint t = PTN_GLOBAL_ID.x; t < pc.p.count; t += pc.p.stride) {
    const uint i = (t / pc.p.width) * pc.p.row + pc.p.offset + t % pc.p.width;
    if (kWide) {
      dx4[t] = kAccumulate ? dx4[t] + dy4[i] : dy4[i];
    } else {
      dx[t] = kAccumulate ? dx[t] + dy[i] : dy[i];
    }
  }
}
