#version 450
#extension GL_GOOGLE_include_directive : require
// db[c] (+)= sum_{b, s} dy[b][c][s], for the tensor described as the small side of
// ConvPush (batch, small_c, small_d/h/w). Two modes, by kSlots:
// - kSlots > 1 (long sums, convolutions): one workgroup per channel; invocation t
//   sums elements t, t + G, ... (G = kSlots), then a tree through shared memory adds
//   the partial sums in an order fixed by G, so results are deterministic and no
//   invocation loops more than (batch * positions) / G times (lavapipe stops any
//   invocation's loops after 65535 iterations).
// - kSlots = 1 (short sums, linear layers: batch * 1 position): one invocation per
//   channel sums in order; a workgroup per channel would cost lavapipe's per-workgroup
//   overhead thousands of times for a handful of additions.
#include "kernel.glsl"
#include "conv_common.glsl"

layout(binding = 0) readonly buffer Dy { float dy[]; };
layout(binding = 1) buffer Db { float db[]; };

layout(constant_id = 3) const uint kSlots = 64;  // invocations per channel, a power of two
shared float partial[kSlots];

// Element i = b * S + s of channel c, walked by steps of `step`: the offset of dy[b][c][s]
// is carried from one to the next instead of divided out (lavapipe divides once per lane).
struct Cursor {
  uint s, at;
};
Cursor cursor(uint c, uint i) {
  const uint S = conv_small_size(), b = conv_div(i, S), s = i - b * S;
  return Cursor(s, (b * pc.p.small_c + c) * S + s);
}
void advance(inout Cursor q, uint step) {
  const uint S = conv_small_size();
  q.s += step;
  q.at += step;
  while (q.s >= S) {
    q.s -= S;
    q.at += (pc.p.small_c - 1) * S;
  }
}

void store(uint c, float sum) { db[c] = (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? db[c] + sum : sum; }

void main() {
  const uint n = pc.p.batch * conv_small_size();
  if (kSlots == 1) {
    const uint c = PTN_GLOBAL_ID.x;
    if (c >= pc.p.small_c) return;
    float acc = 0.0;
    Cursor q = cursor(c, 0);
    for (uint i = 0; i < n; ++i, advance(q, 1)) acc += dy[q.at];
    store(c, acc);
    return;
  }
  const uint c = PTN_GROUP_ID.x, t = gl_LocalInvocationID.x;
  float acc = 0.0;
  Cursor q = cursor(c, t);
  for (uint i = t; i < n; i += kSlots, advance(q, kSlots)) acc += dy[q.at];
  partial[t] = acc;
  barrier();
  for (uint half_size = kSlots / 2; half_size > 0; half_size /= 2) {
    if (t < half_size) partial[t] += partial[t + half_size];
    barrier();
  }
  if (t == 0) store(c, partial[0]);
}
