#version 450
#extension GL_GOOGLE_include_directive : require
// Squared error against a target, its gradient and its per-element loss terms
// (see losses.h); invocation (p, k, b) handles element p of prediction k of object b.
// With kGather the target plane of prediction k is views[k] of the object's stored
// planes, read in place; an index beyond them gives NaN, so the misuse shows in the loss.
#include "kernel.glsl"
#include "losses.h"

layout(constant_id = 3) const bool kGather = false;
layout(constant_id = 4) const bool kAccumulate = false;
PTN_PUSH(LossesPush)
layout(binding = 0) readonly buffer Pred { float pred[]; };
layout(binding = 1) readonly buffer Target { float target[]; };
layout(binding = 2) readonly buffer Views { uint views[]; };  // not read without kGather
layout(binding = 3) buffer Grad { float grad[]; };            // read only with kAccumulate
layout(binding = 4) writeonly buffer Terms { float terms[]; };

void main() {
  const uvec3 id = PTN_GLOBAL_ID;
  if (id.x >= pc.p.plane) return;
  const uint i = (id.z * pc.p.predictions + id.y) * pc.p.plane + id.x;
  const uint v = kGather ? views[id.y] : id.y;
  const float nan = uintBitsToFloat(0x7fc00000u);
  const float t = v < pc.p.targets ? target[(id.z * pc.p.targets + v) * pc.p.plane + id.x] : nan;
  const float d = pred[i] - t;
  const float g = pc.p.grad_scale * d;
  grad[i] = kAccumulate ? grad[i] + g : g;
  terms[i] = pc.p.loss_scale * d * d;
}
