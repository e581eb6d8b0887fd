#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
// col[(lc, tap)][(b, s)] = sum_sc W[sc][lc][tap] * small[b][sc][s]: the first half of
// conv2d backward-data and conv_transpose3d forward (conv_col2im sums the taps).
// With CONV_FLAG_DIRECT (1x1x1 kernel, stride 1, no pad) it writes large[b][lc][s].
// With kColBlocks (for conv_col2im_rows) the columns lie in blocks, one per (tap_d, tap_h),
// (b, s_d, s_h) and lc in that order (lc fastest), each holding its k_w x small_w entries
// (tap_w major) in conv_col_block() floats, whole rgba32f texels. col2im then reads each
// block as whole texels, its lanes (consecutive lc) from consecutive blocks, where runs of
// small_w floats at any alignment, a channel's taps apart, brought up to 6 floats it did
// not use (docs/kernels.md).
#include "kernel.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"
#define GEMM_ACCUMULATE conv_accumulates()

#include "inputs.glsl"

PTN_INPUT_A(0, weight);
PTN_INPUT(1, small);

#define GEMM_M (pc.p.large_c * conv_taps())
#define GEMM_N (pc.p.batch * conv_small_size())
#define GEMM_K pc.p.small_c

layout(constant_id = 11) const bool kColBlocks = false;

struct GemmCol { uint n; uint block_at; uint small_base; uint direct_base; bool valid; };
struct GemmK { uint offset; uint a_at; };

GemmCol gemm_col(uint n) {
  GemmCol c;
  c.valid = n < GEMM_N;
  c.n = n;
  const uint S = conv_small_size(), b = (c.valid ? n / S : 0) + pc.p.batch_begin, s = n % S;
  c.small_base = b * pc.p.small_c * S + s;
  c.direct_base = b * pc.p.large_c * S + s;
  c.block_at = 0;
  if (kColBlocks) {  // n = ((b, s_d, s_h), s_w); the launcher keeps n below 2^21 (conv_div)
    const uint r = conv_div(n, pc.p.small_w);
    c.block_at = r * pc.p.large_c * conv_col_block() + (n - r * pc.p.small_w);
  }
  return c;
}
bool gemm_col_valid(GemmCol c) { return c.valid; }
GemmK gemm_k(uint k) { return GemmK(k * conv_small_size(), k * GEMM_M); }
void gemm_k_next(inout GemmK q) {
  q.offset += conv_small_size();
  q.a_at += GEMM_M;
}

#define GEMM_A weight
#define GEMM_A_ROW_STRIDE 1
uint gemm_a_at(GemmK q) { return q.a_at; }
float gemm_b(GemmK k, GemmCol c) { return c.valid ? PTN_READ(small, c.small_base + k.offset) : 0.0; }

// The column buffer (or, direct, the large tensor), binding 2.
#define GEMM_C_BINDING 2
uint gemm_c_index(uint m, GemmCol c) {
  if (kColBlocks) {  // m = (lc, (tap_d, tap_h), tap_w), below 2^21 too
    const uint lc = conv_div(m, conv_taps()), t = m - lc * conv_taps();
    const uint tdh = conv_div(t, pc.p.k_w), tw = t - tdh * pc.p.k_w;
    const uint blocks_per_tap = pc.p.batch * pc.p.small_d * pc.p.small_h;  // per (tap_d, tap_h) and lc
    return (tdh * blocks_per_tap * pc.p.large_c + lc) * conv_col_block() + tw * pc.p.small_w + c.block_at;
  }
  return (pc.p.flags & CONV_FLAG_DIRECT) != 0 ? c.direct_base + m * conv_small_size() : m * GEMM_N + c.n;
}
float gemm_finish(uint m, float acc, float previous) { return previous + acc; }

#include "gemm.glsl"

void main() { gemm_main(); }
