#version 450
#extension GL_GOOGLE_include_directive : require
// One Adam step in place, in the original's form (Torch optim.adam,
// tf.train.AdamOptimizer): eps added to sqrt(v), the bias corrections folded into
// step_size. Weight decay either as L2 added to the gradient (the original:
// g += wd * p) or, with kDecoupled, as AdamW's p -= lr * wd * p first.
// Invocation i updates floats 4i .. 4i+3 as one vec4 (on lavapipe about twice as fast
// as one float each); the one holding the end of a count that is no multiple of 4
// takes its last floats one by one.
#include "kernel.glsl"
#include "adam.h"

layout(constant_id = 3) const bool kDecoupled = false;
PTN_PUSH(AdamPush)
layout(binding = 0) readonly buffer Hyper { AdamHyper h; };
layout(binding = 1) readonly buffer Grad { float grad[]; };
layout(binding = 1) readonly buffer Grad4 { vec4 grad4[]; };
layout(binding = 2) buffer Param { float param[]; };
layout(binding = 2) buffer Param4 { vec4 param4[]; };
layout(binding = 3) buffer M { float m[]; };
layout(binding = 3) buffer M4 { vec4 m4[]; };
layout(binding = 4) buffer V { float v[]; };
layout(binding = 4) buffer V4 { vec4 v4[]; };

// The step for four floats, or for one in .x.
void update(inout vec4 p, vec4 g, inout vec4 mi, inout vec4 vi) {
  if (kDecoupled) {
    p -= h.lr * h.weight_decay * p;
  } else {
    g += h.weight_decay * p;
  }
  mi = h.beta1 * mi + (1.0 - h.beta1) * g;
  vi = h.beta2 * vi + (1.0 - h.beta2) * (g * g);
  p -= h.step_size * (mi / (sqrt(vi) + h.eps));
}

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (4 * i + 4 <= pc.p.count) {
    vec4 p = param4[i], mi = m4[i], vi = v4[i];
    update(p, grad4[i], mi, vi);
    param4[i] = p;
    m4[i] = mi;
    v4[i] = vi;
  } else {
    for (uint e = 4 * i; e < pc.p.count; ++e) {
      vec4 p = vec4(param[e]), mi = vec4(m[e]), vi = vec4(v[e]);
      update(p, vec4(grad[e]), mi, vi);
      param[e] = p.x;
      m[e] = mi.x;
      v[e] = vi.x;
    }
  }
}
