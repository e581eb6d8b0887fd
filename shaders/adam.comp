#version 450
#extension GL_GOOGLE_include_directive : require
// One Adam step in place, in the original's form (Torch optim.adam,
// tf.train.AdamOptimizer): eps added to sqrt(v), the bias corrections folded into
// step_size. Weight decay either as L2 added to the gradient (the original:
// g += wd * p) or, with kDecoupled, as AdamW's p -= lr * wd * p first.
// param, m and v are each bound twice, as input and output (stream.glsl). A parameter
// that comes out NaN or Inf sets nonfinite[0] to 1, so the step that made it is known
// without another pass over the weights (nn/adam.h).
#include "kernel.glsl"
#include "stream.glsl"
#include "adam.h"

layout(constant_id = 3) const bool kDecoupled = false;
PTN_PUSH(AdamPush)
layout(binding = 0) readonly buffer Hyper { AdamHyper h; };
PTN_STREAM_IN(1, grad);
PTN_STREAM_IN(2, param_in);
PTN_STREAM_IN(3, m_in);
PTN_STREAM_IN(4, v_in);
PTN_STREAM_OUT(5, param);
PTN_STREAM_OUT(6, m);
PTN_STREAM_OUT(7, v);
layout(binding = 8) buffer NonFinite { uint nonfinite[]; };

// The step for four floats (or one in .x); returns whether a new parameter is not finite.
bool update(inout vec4 p, vec4 g, inout vec4 mi, inout vec4 vi) {
  if (kDecoupled) {
    p -= h.lr * h.weight_decay * p;
  } else {
    g += h.weight_decay * p;
  }
  mi = h.beta1 * mi + (1.0 - h.beta1) * g;
  vi = h.beta2 * vi + (1.0 - h.beta2) * (g * g);
  p -= h.step_size * (mi / (sqrt(vi) + h.eps));
  return any(isnan(p)) || any(isinf(p));
}

bool update4(uint t, out vec4 p, out vec4 mi, out vec4 vi) {
  p = PTN_LOAD4(param_in, t);
  mi = PTN_LOAD4(m_in, t);
  vi = PTN_LOAD4(v_in, t);
  return update(p, PTN_LOAD4(grad, t), mi, vi);
}

void main() {
  const uint t = PTN_GLOBAL_ID.x;
  bool bad = false;
#ifdef PTN_STREAM_CPU
  if (8u * t >= pc.p.count) return;
  vec4 p0, m0, v0, p1, m1, v1;
  bad = update4(2u * t, p0, m0, v0);
  bad = update4(2u * t + 1u, p1, m1, v1) || bad;
  PTN_STORE8(param, t, p0, p1);
  PTN_STORE8(m, t, m0, m1);
  PTN_STORE8(v, t, v0, v1);
#else
  if (4u * t + 4u <= pc.p.count) {
    vec4 p, mi, vi;
    bad = update4(t, p, mi, vi);
    PTN_STORE4(param, t, p);
    PTN_STORE4(m, t, mi);
    PTN_STORE4(v, t, vi);
  } else {
    for (uint e = 4u * t; e < pc.p.count; ++e) {
      vec4 p = vec4(PTN_LOAD1(param_in, e)), mi = vec4(PTN_LOAD1(m_in, e)), vi = vec4(PTN_LOAD1(v_in, e));
      bad = update(p, vec4(PTN_LOAD1(grad, e)), mi, vi) || bad;
      PTN_STORE1(param, e, p.x);
      PTN_STORE1(m, e, mi.x);
      PTN_STORE1(v, e, vi.x);
    }
  }
#endif
  if (bad) nonfinite[0] = 1u;
}
