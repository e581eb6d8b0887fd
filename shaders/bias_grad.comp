#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// db[c] (+)= sum_{b, s} dy[b][c][s], for the tensor described as the small side of
// ConvPush (batch, small_c, small_d/h/w). Two modes, by kSlots:
// - kSlots > 1 (long sums, convolutions): one workgroup per channel, summing whole texels
//   (4 floats from a multiple of 4 in dy) with the floats outside the channel's rows
//   masked to 0. Row (b, c) of S floats starts at r0 = (b * small_c + c) * S and is
//   covered by T = (S + 6) / 4 texels from r0 / 4 (the last one or two past the row are
//   all masked where r0 % 4 leaves room). Entry e = b * T + k of the channel is texel k of
//   row b; slot t (of kSlots) adds entries t, t + kSlots, ... as a vec4, then a tree
//   through shared memory adds the slots and the vec4's components in an order fixed by
//   kSlots, so results are deterministic and no invocation loops more than
//   batch * T / kSlots times (lavapipe stops any invocation's loops after 65535).
// - kSlots = 1 (short sums, linear layers: batch * 1 position): one invocation per
//   channel sums in order; a workgroup per channel would cost lavapipe's per-workgroup
//   overhead thousands of times for a handful of additions.
// The CPU build (bias_grad_cpu, PTN_STREAM_CPU) reads dy as rgba32f texels, each a few
// 16-byte loads where lavapipe would loop over the lanes for each float of a storage
// load, and gives invocation u of W = kSlots / kRun the kRun slots u, u + W, ..., so a
// workgroup is one subgroup (at 512 bits) and each step of its lanes reads W consecutive
// texels. Both builds add the same vec4s in the same order: the
// same bits.
#include "kernel.glsl"
#include "conv_common.glsl"
#ifdef PTN_STREAM_CPU
layout(binding = 0, rgba32f) uniform readonly imageBuffer dy4;
float dy_at(uint e) { return imageLoad(dy4, int(e / 4u))[e % 4u]; }
#else
layout(binding = 0) readonly buffer Dy { float dy[]; };
float dy_at(uint e) { return dy[e]; }
#endif
layout(binding = 1) buffer Db { float db[]; };

layout(constant_id = 3) const uint kSlots = 64;  // slots (partial sums) per channel, a power of two
layout(constant_id = 4) const uint kRun = 1;     // slots an invocation: a power of two, at most kSlots and 16
shared vec4 partial[kSlots / kRun];

void store(uint c, float sum) { db[c] = (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? db[c] + sum : sum; }

// The sum of one channel in order, one invocation per channel, in one loop whose offset
// steps from row (b, c) to row (b + 1, c) by a select (a nested loop over the positions
// was slower for the linear layers' sums, one position each).
void serial_sum() {
  const uint c = PTN_GLOBAL_ID.x, S = conv_small_size();
  if (c >= pc.p.small_c) return;
  float acc = 0.0;
  uint at = c * S, s = 0;
  for (uint i = 0; i < pc.p.batch * S; ++i) {
    acc += dy_at(at);
    ++s;
    const bool wrap = s == S;
    at += wrap ? (pc.p.small_c - 1u) * S + 1u : 1u;
    s = wrap ? 0u : s;
  }
  store(c, acc);
}

// Texel k of row (b, c), its floats outside the row (or past the last row) as 0.
vec4 row_texel(uint b, uint c, uint k) {
  const uint S = conv_small_size(), r0 = (b * pc.p.small_c + c) * S, q = r0 / 4u + k;
  // Positions in the row of the texel's floats; those before the row wrap past S.
  const uvec4 pos = 4u * k + uvec4(0, 1, 2, 3) - r0 % 4u;
  const bvec4 in_row = b < pc.p.batch ? lessThan(pos, uvec4(S)) : bvec4(false);
#ifdef PTN_STREAM_CPU
  const vec4 v = imageLoad(dy4, min(int(q), imageSize(dy4) - 1));
#else
  vec4 v;
  for (uint i = 0; i < 4u; ++i) v[i] = in_row[i] ? dy[4u * q + i] : 0.0;
#endif
  return mix(vec4(0.0), v, in_row);  // a select: NaNs of other rows stay out
}

void main() {
  if (kSlots == 1) {
    serial_sum();
    return;
  }
  const uint S = conv_small_size(), T = (S + 6u) / 4u, c = PTN_GROUP_ID.x, u = gl_LocalInvocationID.x;
  const uint W = gl_WorkGroupSize.x;  // kSlots / kRun
  // Entry u + m * W is texel k of row b, for slot u + (m % kRun) * W.
  const uint rows_a_step = W / T, k_a_step = W % T;
  uint b = u / T, k = u % T;
  vec4 acc[kRun];
  [[unroll]] for (uint a = 0; a < kRun; ++a) acc[a] = vec4(0.0);
  while (b < pc.p.batch) {
    [[unroll]] for (uint a = 0; a < kRun; ++a) {
      acc[a] += row_texel(b, c, k);
      k += k_a_step;
      const bool wrap = k >= T;  // a select, not a branch: lanes wrap at different steps
      b += rows_a_step + (wrap ? 1u : 0u);
      k = wrap ? k - T : k;
    }
  }
  // The tree: slot t += slot t + h for h = kSlots / 2, ..., 1. Down to h = W the pairs
  // are one invocation's slots, a and a + h / W, in registers (both loops with constant
  // bounds, so that they unroll and acc stays in registers); below W through shared memory.
  [[unroll]] for (uint l = 0; l < 4u; ++l)
    [[unroll]] for (uint a = 0; a < 8u; ++a)
      if (a < (8u >> l) && (8u >> l) < kRun) acc[a] += acc[a + (8u >> l)];
  partial[u] = acc[0];
  barrier();
  for (uint half_size = W / 2u; half_size > 0; half_size /= 2u) {
    if (u < half_size) partial[u] += partial[u + half_size];
    barrier();
  }
  if (u == 0) {
    const vec4 p = partial[0];
    store(c, (p.x + p.y) + (p.z + p.w));
  }
}
