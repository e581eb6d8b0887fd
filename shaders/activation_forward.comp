#version 450
#extension GL_GOOGLE_include_directive : require
// y = f(x), f the specialization constant kActivation. Invocation i updates floats
// 4i .. 4i+3 as one vec4 (on lavapipe about twice as fast as one float each); the
// invocation holding the end of a count that is no multiple of 4 takes its last floats one by one.
#include "kernel.glsl"
#include "activation.glsl"

layout(constant_id = 3) const uint kActivation = 0u;
PTN_PUSH(ActivationPush)
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 0) readonly buffer X4 { vec4 x4[]; };
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (4 * i + 4 <= pc.p.count) {
    y4[i] = activation_apply(kActivation, x4[i]);
  } else {
    for (uint e = 4 * i; e < pc.p.count; ++e) y[e] = activation_apply(kActivation, x[e]);
  }
}
