#version 450
#extension GL_GOOGLE_include_directive : require
// dx = dy * f'(x), with f' taken from the forward output y; four floats per
// invocation as in activation_forward.comp.
#include "kernel.glsl"
#include "activation.glsl"

layout(constant_id = 3) const uint kActivation = 0u;
PTN_PUSH(ActivationPush)
layout(binding = 0) readonly buffer Y { float y[]; };
layout(binding = 0) readonly buffer Y4 { vec4 y4[]; };
layout(binding = 1) readonly buffer DY { float dy[]; };
layout(binding = 1) readonly buffer DY4 { vec4 dy4[]; };
layout(binding = 2) writeonly buffer DX { float dx[]; };
layout(binding = 2) writeonly buffer DX4 { vec4 dx4[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (4 * i + 4 <= pc.p.count) {
    dx4[i] = dy4[i] * activation_grad(kActivation, y4[i]);
  } else {
    for (uint e = 4 * i; e < pc.p.count; ++e) dx[e] = dy[e] * activation_grad(kActivation, y[e]);
  }
}
