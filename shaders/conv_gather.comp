#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
// out_small[b][sc][s] = act(bias[sc] + sum_{lc, tap} W[sc][lc][tap] * large[b][lc][s*stride - pad + tap]).
// conv2d forward, conv_transpose3d backward-data, linear forward. With CONV_FLAG_FLIP
// it reads W[lc][sc][taps - 1 - tap] instead: conv2d's backward-data at stride 1 is the
// gather convolution of dy with the weight transposed and flipped, no column buffer.
#include "kernel.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"
#define GEMM_ACCUMULATE conv_accumulates()

#include "inputs.glsl"

PTN_INPUT_A(0, weight);
PTN_INPUT(1, large);
layout(binding = 2) readonly buffer Bias { float bias[]; };

#define GEMM_M pc.p.small_c
#define GEMM_N (pc.p.batch * conv_small_size())
#define GEMM_K (pc.p.large_c * conv_taps())

struct GemmCol { ivec3 origin; uint large_base; uint out_base; bool valid; };
struct GemmK { uint k; uint channel_offset; ivec3 tap; uint a_at; };

bool conv_flip() { return (pc.p.flags & CONV_FLAG_FLIP) != 0; }

GemmCol gemm_col(uint n) {
  GemmCol c;
  c.valid = n < GEMM_N;
  const uint S = conv_small_size(), b = c.valid ? n / S : 0, s = n % S;
  c.origin = conv_origin(ivec3(conv_unflatten(s, pc.p.small_h, pc.p.small_w)));
  c.large_base = b * pc.p.large_c * conv_large_size();
  c.out_base = b * pc.p.small_c * S + s;
  return c;
}
bool gemm_col_valid(GemmCol c) { return c.valid; }

GemmK gemm_k(uint k) {
  const uint T = conv_taps(), c = k / T, t = k % T;
  const uint a_at = conv_flip() ? c * pc.p.small_c * T + (T - 1 - t) : k;
  return GemmK(k, c * conv_large_size(), ivec3(conv_unflatten(t, pc.p.k_h, pc.p.k_w)), a_at);
}
void gemm_k_next(inout GemmK q) {
  q.k += 1;
  // The tap's w, h, d and then the channel, each carrying into the next.
  const bvec3 wrap = conv_step(q.tap, ivec3(pc.p.k_d, pc.p.k_h, pc.p.k_w));
  if (wrap.x) q.channel_offset += conv_large_size();
  // Flipped: taps run backwards within a channel, channels are small_c x taps apart.
  const uint T = conv_taps();
  q.a_at = !conv_flip() ? q.k : wrap.x ? q.a_at + pc.p.small_c * T + T - 1 : q.a_at - 1;
}

#define GEMM_A weight
// CONV_FLAG_PADDED_A: a copy with each row a cache line longer, where rows a multiple of
// 4 KiB apart would map the 8 x lanes rows a step reads to one cache set (nn/conv_gemm.cpp).
#define GEMM_A_ROW_STRIDE \
  (conv_flip() ? conv_taps() : (pc.p.flags & CONV_FLAG_PADDED_A) != 0 ? GEMM_K + CONV_A_PAD : GEMM_K)
uint gemm_a_at(GemmK q) { return q.a_at; }

float gemm_b(GemmK k, GemmCol c) {
  const int i = conv_large_index(c.origin + k.tap);
  return (c.valid && i >= 0) ? PTN_READ(large, c.large_base + k.channel_offset + uint(i)) : 0.0;
}

// out_small, binding 3.
#define GEMM_C_BINDING 3
uint gemm_c_index(uint m, GemmCol c) { return c.out_base + m * conv_small_size(); }
float gemm_finish(uint m, float acc, float previous) {
  return conv_output(acc, previous, conv_adds_bias() ? bias[m] : 0.0);
}

#include "gemm.glsl"

void main() { gemm_main(); }
