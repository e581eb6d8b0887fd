#version 450
#extension GL_GOOGLE_include_directive : require
// conv_col2im for CPU devices: the same sums as conv_col2im.comp, in the same order, one
// invocation per output row (b, lc, l_d, l_h) and all of its l_w at once.
//
// Why: along w the geometry is fixed by specialization constants, so the row's outputs are
// registers and the loops over taps and small positions are unrolled. Each (tap_d, tap_h,
// tap_w) then reads one run of small_w consecutive column entries, as rgba32f texels (a
// 16-byte gather per lane where lavapipe gathers 4 bytes for an r32f one) shifted by the
// run's offset modulo 4; conv_col2im.comp reads each entry with a gather of its own. Lanes
// take consecutive lc, so every lane has the same taps and trip counts.
#include "kernel.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"
#include "texel_run.glsl"

layout(binding = 0, rgba32f) uniform readonly imageBuffer col;
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Out { float large[]; };

// The w axis, equal to the push constants' (the launcher checks they fit).
layout(constant_id = 3) const int kLargeW = 1;
layout(constant_id = 4) const int kSmallW = 1;
layout(constant_id = 5) const int kKW = 1;
layout(constant_id = 6) const int kSW = 1;
layout(constant_id = 7) const int kPW = 0;
const int kTexels = PTN_RUN_TEXELS(kSmallW);

void main() {
  const uint S = conv_small_size(), T = conv_taps(), N = pc.p.batch * S;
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
  const uint base = lc * T * N + b * S;
  const int last_texel = imageSize(col) - 1;

  float acc[kLargeW];
  for (int w = 0; w < kLargeW; ++w) acc[w] = 0.0;
  for (int md = m_begin.x; md < m_end.x; ++md) {
    const int td = t0.x + md * stride.x, sd = s0.x - md;
    for (int mh = m_begin.y; mh < m_end.y; ++mh) {
      const int th = t0.y + mh * stride.y, sh = s0.y - mh;
      const uint row_s = base + uint((sd * small.y + sh) * kSmallW);
      const uint row_t = uint((td * ksize.y + th) * kKW);
      for (int tw = 0; tw < kKW; ++tw) {
        // The run col[at .. at + kSmallW - 1]: texels at / 4 .., shifted by at % 4.
        const uint at = (row_t + uint(tw)) * N + row_s, first = at / 4u, shift = at % 4u;
        float f[4 * kTexels];
        PTN_LOAD_RUN(col, first, last_texel, kTexels, f);
        for (int sw = 0; sw < kSmallW; ++sw) {
          const int lw = sw * kSW - kPW + tw;
          if (lw < 0 || lw >= kLargeW) continue;
          acc[lw] += PTN_RUN_AT(f, shift, sw);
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
