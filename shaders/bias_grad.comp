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
// The CPU build (bias_grad_cpu, PTN_STREAM_CPU) reads dy as rgba32f texels and gives each
// invocation kRun consecutive slots, whose elements are then runs of kRun consecutive
// floats: a few 16-byte loads where lavapipe would loop over the lanes for each float.
// The tree adds the same pairs of slots, so the sums are the storage build's bit for bit,
// with kRun times fewer invocations (lavapipe switches between a workgroup's subgroups at
// every barrier).
#include "kernel.glsl"
#include "conv_common.glsl"
#ifdef PTN_STREAM_CPU
#include "stream.glsl"
#include "texel_run.glsl"
PTN_STREAM_IN(0, dy);
#define DY(at) PTN_LOAD1(dy, at)
#else
layout(binding = 0) readonly buffer Dy { float dy[]; };
#define DY(at) dy[at]
#endif
layout(binding = 1) buffer Db { float db[]; };

layout(constant_id = 3) const uint kSlots = 64;  // slots (partial sums) per channel, a power of two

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

// The sum of one channel in order, one invocation per channel.
void serial_sum() {
  const uint c = PTN_GLOBAL_ID.x;
  if (c >= pc.p.small_c) return;
  float acc = 0.0;
  Cursor q = cursor(c, 0);
  for (uint i = 0; i < pc.p.batch * conv_small_size(); ++i, advance(q, 1)) acc += DY(q.at);
  store(c, acc);
}

#ifdef PTN_STREAM_CPU
layout(constant_id = 4) const uint kRun = 16;  // slots an invocation: a multiple of 4, at most kSlots
const uint kTexels = PTN_RUN_TEXELS(kRun);
shared vec4 partial[(kSlots + 3u) / 4u];  // one in the serial mode

// Floats at .. at + kRun - 1 of dy.
void load_run(uint at, out float f[kRun]) {
  float t[4 * kTexels];
  const uint shift = at % 4u;
  PTN_LOAD_RUN(dy, at / 4u, imageSize(dy) - 1, kTexels, t);
  for (uint j = 0; j < kRun; ++j) f[j] = PTN_RUN_AT(t, shift, j);
}

void main() {
  if (kSlots == 1) {
    serial_sum();
    return;
  }
  const uint S = conv_small_size(), n = pc.p.batch * S, c = PTN_GROUP_ID.x, u = gl_LocalInvocationID.x;
  const uint wrap = (pc.p.small_c - 1u) * S;  // from the end of row (b, c) to row (b + 1, c)
  float acc[kRun];
  for (uint j = 0; j < kRun; ++j) acc[j] = 0.0;
  Cursor q = cursor(c, kRun * u);
  for (uint i = kRun * u; i < n; i += kSlots, advance(q, kSlots)) {
    // Elements i .. i + kRun - 1: row (b, c) from q.at, the rest from row (b + 1, c) (kRun <=
    // S) or one by one; those from n on add 0.
    float f[kRun];
    load_run(q.at, f);
    const uint in_row = S - q.s;
    if (in_row < kRun) {
      if (kRun <= S) {
        float g[kRun];
        load_run(q.at + wrap, g);
        for (uint j = 0; j < kRun; ++j) f[j] = j < in_row ? f[j] : g[j];
      } else {
        uint s = q.s, at = q.at;  // advance(1) without its loop, so that this one unrolls
        for (uint j = 0; j < kRun; ++j) {
          f[j] = i + j < n ? DY(at) : 0.0;
          ++s;
          ++at;
          at += s == S ? wrap : 0u;
          s = s == S ? 0u : s;
        }
      }
    }
    for (uint j = 0; j < kRun; ++j) acc[j] += i + j < n ? f[j] : 0.0;
  }
  for (uint j = 0; j < kRun; j += 4) partial[(kRun * u + j) / 4u] = vec4(acc[j], acc[j + 1], acc[j + 2], acc[j + 3]);
  barrier();
  // Slot t += slot t + half, as in the storage build: for half >= 4 vec4 t / 4 += vec4
  // (t + half) / 4, component by component; then half = 2 and 1 inside vec4 0.
  for (uint half_size = kSlots / 8u; half_size > 0; half_size /= 2) {
    for (uint v = u; v < half_size; v += gl_WorkGroupSize.x) partial[v] += partial[v + half_size];
    barrier();
  }
  if (u == 0) {
    const vec4 p = partial[0];
    store(c, (p.x + p.z) + (p.y + p.w));
  }
}
#else
shared float partial[kSlots];

void main() {
  if (kSlots == 1) {
    serial_sum();
    return;
  }
  const uint n = pc.p.batch * conv_small_size();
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
#endif
