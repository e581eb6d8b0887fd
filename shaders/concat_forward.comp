#version 450
#extension GL_GOOGLE_include_directive : require
// y = [x1 | x2] (concat.h). Invocations go through x1, then through x2, in their own
// order, so that all but one subgroup read one of the two only; vec4s with kWide.
#include "kernel.glsl"
#include "concat.h"

layout(constant_id = 3) const bool kWide = false;
PTN_PUSH(ConcatPush)
layout(binding = 0) readonly buffer X1 { float x1[]; };
layout(binding = 0) readonly buffer X14 { vec4 x1_4[]; };
layout(binding = 1) readonly buffer X2 { float x2[]; };
layout(binding = 1) readonly buffer X24 { vec4 x2_4[]; };
layout(binding = 2) writeonly buffer Y { float y[]; };
layout(binding = 2) writeonly buffer Y4 { vec4 y4[]; };

void main() {
  for (uint t = PTN_GLOBAL_ID.x; t < pc.p.count; t += pc.p.stride) {
    const bool second = t >= pc.p.first;
    const uint u = second ? t - pc.p.first : t;  // unit of x1 or x2
    const uint width = second ? pc.p.width2 : pc.p.width1;
    const uint o = (u / width) * (pc.p.width1 + pc.p.width2) + (second ? pc.p.width1 : 0u) + u % width;
    if (kWide) {
      y4[o] = second ? x2_4[u] : x1_4[u];
    } else {
      y[o] = second ? x2[u] : x1[u];
    }
  }
}
