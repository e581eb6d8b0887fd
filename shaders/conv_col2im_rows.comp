#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// conv_col2im for CPU devices: the same sums as conv_col2im.comp, in the same order, one
// invocation per output row (b, lc, l_d, l_h) and all of its l_w at once, from columns in
// conv_col.comp's blocks (kColBlocks).
//
// Why: along w the geometry is fixed by specialization constants, so the row's outputs are
// registers and the loops over taps and small positions are unrolled. Each (tap_d, tap_h)
// and small (s_d, s_h) then reads its block, all k_w x small_w entries, as whole rgba32f
// texels (a 16-byte gather per lane where lavapipe gathers 4 bytes for an r32f one);
// conv_col2im.comp reads each entry with a gather of its own. Lanes take consecutive lc,
// so every lane has the same taps and trip counts.
#include "kernel.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"

layout(binding = 0, rgba32f) uniform readonly imageBuffer col;
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Out { float large[]; };

// The w axis, equal to the push constants' (the launcher checks they fit).
layout(constant_id = 3) const int kLargeW = 1;
layout(constant_id = 4) const int kSmallW = 1;
layout(constant_id = 5) const int kKW = 1;
layout(constant_id = 6) const int kSW = 1;
layout(constant_id = 7) const int kPW = 0;
const int kBlockTexels = CONV_COL_BLOCK(kKW, kSmallW) / 4;

void main() {
  const uint e = PTN_GLOBAL_ID.x;
  const uint rows = pc.p.batch * pc.p.large_d * pc.p.large_h;
  const uint row = conv_div(e, pc.p.large_c), lc = e - row * pc.p.large_c;
  if (row >= rows) return;
  const uint bd = conv_div(row, pc.p.large_h), lh = row - bd * pc.p.large_h;
  const uint b = conv_div(bd, pc.p.large_d), ld = bd - b * pc.p.large_d;
  const ivec2 stride = ivec2(pc.p.s_d, pc.p.s_h), pad = ivec2(pc.p.p_d, pc.p.p_h);
  const ivec2 ksize = ivec2(pc.p.k_d, pc.p.k_h), small = ivec2(pc.p.small_d, pc.p.small_h);
  // Along d and h, as in conv_col2im.comp: taps t0 + stride * m from small position s0 - m.
  const ivec2 s0 = conv_div(ivec2(ld, lh) + pad, stride);
  const ivec2 t0 = ivec2(ld, lh) + pad - s0 * stride;
  const ivec2 m_end = min(conv_div(ksize - t0 + stride - 1, stride), s0 + 1);
  const ivec2 m_begin = max(s0 - small + 1, ivec2(0));
  // Blocks ((t_d, t_h), (b, s_d, s_h), lc), lc fastest (conv_col.comp's kColBlocks).
  const uint blocks_per_tap = pc.p.batch * pc.p.small_d * pc.p.small_h;  // per (tap_d, tap_h) and lc

  float acc[kLargeW];
  for (int w = 0; w < kLargeW; ++w) acc[w] = 0.0;
  for (int md = m_begin.x; md < m_end.x; ++md) {
    const int td = t0.x + md * stride.x, sd = s0.x - md;
    for (int mh = m_begin.y; mh < m_end.y; ++mh) {
      const int th = t0.y + mh * stride.y, sh = s0.y - mh;
      const uint block =
          ((uint(td) * pc.p.k_h + uint(th)) * blocks_per_tap + (b * pc.p.small_d + uint(sd)) * pc.p.small_h + uint(sh)) *
              pc.p.large_c +
          lc;
      // Entry j of the block is (tap_w, s_w) = (j / kSmallW, j % kSmallW), constants once
      // the loops unroll (forced: NIR's own limits left deconv3's 23 texels a loop, and
      // acc then needs variable indices), one texel live at a time.
      [[unroll]] for (int q = 0; q < kBlockTexels; ++q) {
        const vec4 v = imageLoad(col, int(block) * kBlockTexels + q);
        [[unroll]] for (int c = 0; c < 4; ++c) {
          const int j = 4 * q + c, tw = j / kSmallW, sw = j - tw * kSmallW, lw = sw * kSW - kPW + tw;
          if (j < kKW * kSmallW && lw >= 0 && lw < kLargeW) acc[lw] += v[c];
        }
      }
    }
  }
  const float bias_value = conv_adds_bias() ? bias[lc] : 0.0;
  const bool accumulate = conv_accumulates();
  const uint i = (((b + pc.p.batch_begin) * pc.p.large_c + lc) * pc.p.large_d + ld) * pc.p.large_h * kLargeW +
                 lh * kLargeW;
  for (int w = 0; w < kLargeW; ++w)
    large[i + w] = conv_output(acc[w], accumulate ? large[i + w] : 0.0, bias_value);
}
