#version 450
#extension GL_GOOGLE_include_directive : require
// y = alpha * x, four floats per invocation as in activation_forward.comp. x and y may
// be the same view (in place): each invocation reads its floats before writing them.
#include "kernel.glsl"
#include "scale.h"

PTN_PUSH(ScalePush)
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 0) readonly buffer X4 { vec4 x4[]; };
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (4 * i + 4 <= pc.p.count) {
    y4[i] = pc.p.alpha * x4[i];
  } else {
    for (uint e = 4 * i; e < pc.p.count; ++e) y[e] = pc.p.alpha * x[e];
  }
}
