#version 450
#extension GL_GOOGLE_include_directive : require
// y = value, one element per invocation.
#include "kernel.glsl"
#include "fill.h"

PTN_PUSH(FillPush)
layout(binding = 0) writeonly buffer Y { float y[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (i < pc.p.count) y[i] = pc.p.value;
}
