#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
// dW[sc][lc][tap] (+)= sum_{b, s} small[b][sc][s] * large[b][lc][s*stride - pad + tap]:
// the weight gradient of conv2d (small = dy, large = x), conv_transpose3d
// (small = x, large = dy) and linear; small may be laid out channels last.
#include "kernel.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"
#define GEMM_ACCUMULATE conv_accumulates()

#include "inputs.glsl"

PTN_INPUT_A(0, small);
PTN_INPUT(1, large);

#define GEMM_M pc.p.small_c
#define GEMM_N (pc.p.large_c * conv_taps())
#define GEMM_K (pc.p.batch * conv_small_size())

struct GemmCol { uint n; uint channel_offset; ivec3 tap; bool valid; };
struct GemmK { uint small_base; uint large_base; ivec3 position; ivec3 origin; };

GemmCol gemm_col(uint n) {
  GemmCol c;
  c.valid = n < GEMM_N;
  c.n = n;
  const uint T = conv_taps();
  c.channel_offset = (c.valid ? n / T : 0) * conv_large_size();
  c.tap = ivec3(conv_unflatten(n % T, pc.p.k_h, pc.p.k_w));
  return c;
}
bool gemm_col_valid(GemmCol c) { return c.valid; }

// With CONV_FLAG_CHANNELS_LAST small is [batch][positions][small_c] (nn/channels_last.h):
// A(m, k) is small[k * small_c + m], 4 rows a texel.
bool conv_channels_last() { return (pc.p.flags & CONV_FLAG_CHANNELS_LAST) != 0; }

// With CONV_FLAG_PADDED_A each row (b, sc) of small is CONV_A_PAD floats longer than its
// positions (nn/conv_gemm.cpp: rows a multiple of 4 KiB apart share a cache set).
uint conv_small_row() {
  return conv_small_size() + ((pc.p.flags & CONV_FLAG_PADDED_A) != 0 ? CONV_A_PAD : 0u);
}

GemmK gemm_k(uint k) {
  const uint S = conv_small_size(), b = k / S, s = k % S;
  const ivec3 position = ivec3(conv_unflatten(s, pc.p.small_h, pc.p.small_w));
  const uint small_base = conv_channels_last() ? k * pc.p.small_c : b * pc.p.small_c * conv_small_row() + s;
  return GemmK(small_base, b * pc.p.large_c * conv_large_size(), position, conv_origin(position));
}
void gemm_k_next(inout GemmK q) {
  q.small_base += conv_channels_last() ? pc.p.small_c : 1;
  // The position's w, h, d and then the batch, each carrying into the next.
  const bvec3 wrap = conv_step(q.position, ivec3(pc.p.small_d, pc.p.small_h, pc.p.small_w));
  if (wrap.x) {
    const uint R = conv_small_row();
    if (!conv_channels_last()) q.small_base += (pc.p.small_c - 1) * R + (R - conv_small_size());
    q.large_base += pc.p.large_c * conv_large_size();
  }
  q.origin = conv_origin(q.position);
}

#define GEMM_A small
#define GEMM_A_ROW_STRIDE (conv_channels_last() ? 1u : conv_small_row())
uint gemm_a_at(GemmK q) { return q.small_base; }

float gemm_b(GemmK k, GemmCol c) {
  const int i = conv_large_index(k.origin + c.tap);
  return (c.valid && i >= 0) ? PTN_READ(large, k.large_base + c.channel_offset + uint(i)) : 0.0;
}

// The weight gradient, binding 2.
#define GEMM_C_BINDING 2
uint gemm_c_index(uint m, GemmCol c) { return m * GEMM_N + c.n; }
float gemm_finish(uint m, float acc, float previous) { return previous + acc; }

#include "gemm.glsl"

void main() { gemm_main(); }
