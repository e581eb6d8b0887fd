#version 450
#extension GL_GOOGLE_include_directive : require
// Squared error against a target, its gradient and its loss terms (see losses.h). With
// kGather the target plane of prediction k is views[k] of the object's stored planes, read
// in place; an index beyond them gives NaN, so the misuse shows in the loss. Two builds
// (stream.glsl, nn/losses.cpp picks one):
// - losses (GPUs, and planes no multiple of 8): invocation (p, k, b) handles element p of
//   prediction k of object b, one term per element.
// - losses_cpu (CPU devices): invocation (x, k, b) handles kChunks chunks of 8 elements,
//   read as rgba32f texels, writes each chunk's gradient as one u64vec4 and the sum of all
//   its terms as one float: lavapipe's scalar storage accesses made the storage build slow,
//   and with 8 chunks the terms left are few enough for one reduce_sum pass.
#include "kernel.glsl"
#include "stream.glsl"
#include "losses.h"

layout(constant_id = 3) const bool kGather = false;
layout(constant_id = 4) const bool kAccumulate = false;
PTN_PUSH(LossesPush)
layout(binding = 2) readonly buffer Views { uint views[]; };  // not read without kGather
layout(binding = 4) writeonly buffer Terms { float terms[]; };

#ifdef PTN_STREAM_CPU
layout(constant_id = 5) const uint kChunks = 1;  // chunks of 8 elements an invocation
PTN_STREAM_IN(0, pred);
PTN_STREAM_IN(1, target);
PTN_STREAM_OUT(3, grad);
PTN_STREAM_IN(5, grad_in);  // the same floats as grad; read only with kAccumulate

void main() {
  const uvec3 id = PTN_GLOBAL_ID;
  const uint per_plane = pc.p.plane / (8u * kChunks);  // invocations a plane
  if (id.x >= per_plane) return;
  const uint v = kGather ? views[id.y] : id.y;
  const uint row = id.z * pc.p.predictions + id.y, first = (row * per_plane + id.x) * kChunks;
  const uint at = ((id.z * pc.p.targets + v) * per_plane + id.x) * kChunks;
  float sum = 0.0;
  for (uint c = 0; c < kChunks; ++c) {
    const uint chunk = first + c;  // floats 8 chunk .. 8 chunk + 7
    vec4 d0 = vec4(uintBitsToFloat(0x7fc00000u)), d1 = d0;
    if (v < pc.p.targets) {
      d0 = PTN_LOAD4(pred, 2u * chunk) - PTN_LOAD4(target, 2u * (at + c));
      d1 = PTN_LOAD4(pred, 2u * chunk + 1u) - PTN_LOAD4(target, 2u * (at + c) + 1u);
    }
    vec4 g0 = pc.p.grad_scale * d0, g1 = pc.p.grad_scale * d1;
    if (kAccumulate) {
      g0 = PTN_LOAD4(grad_in, 2u * chunk) + g0;
      g1 = PTN_LOAD4(grad_in, 2u * chunk + 1u) + g1;
    }
    PTN_STORE8(grad, chunk, g0, g1);
    const vec4 s = d0 * d0 + d1 * d1;
    sum += (s.x + s.y) + (s.z + s.w);
  }
  terms[row * per_plane + id.x] = pc.p.loss_scale * sum;
}
#else
layout(binding = 0) readonly buffer Pred { float pred[]; };
layout(binding = 1) readonly buffer Target { float target[]; };
layout(binding = 3) buffer Grad { float grad[]; };  // read only with kAccumulate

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
#endif
