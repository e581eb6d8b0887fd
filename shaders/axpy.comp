#version 450
#extension GL_GOOGLE_include_directive : require
// y += alpha * x, one element per invocation (x and y may not alias).
#include "kernel.glsl"
#include "axpy.h"

PTN_PUSH(AxpyPush)
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 1) buffer Y { float y[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (i < pc.p.count) y[i] += pc.p.alpha * x[i];
}
