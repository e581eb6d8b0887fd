#version 450
#extension GL_GOOGLE_include_directive : require
// large[b][lc][l] = act(bias[lc] + sum over taps and small positions s with
// s*stride - pad + tap = l of col[(lc, tap)][(b, s)]), in a fixed order: a gather,
// so the sum is deterministic. For the objects batch_begin.. (the column buffer holds
// only theirs).
//
// Invocations are ordered so that neighbours share the taps that reach them: consecutive
// ones take the outputs l_w = r, r + S, r + 2S, ... (S the w stride) of one row (b, lc,
// l_d) and residue r, padded to a multiple of 8 per row and residue. Their taps are then
// the same, the loops' trip counts uniform, and the column entries they read consecutive
// (one gather for all lanes where col is a texel buffer, PTN_TEXEL_INPUTS). Each
// invocation walks all of l_h: lavapipe's fixed cost per invocation was half of deconv2's
// col2im (55 ms on a family-26 host) with one output each.
#include "kernel.glsl"
#include "inputs.glsl"
#include "conv_common.glsl"
#include "conv_epilogue.glsl"

PTN_INPUT(0, col);
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Out { float large[]; };

void main() {
  const uint S = conv_small_size(), T = conv_taps(), N = pc.p.batch * S;
  const uint per_residue = conv_div(pc.p.large_w + pc.p.s_w - 1, pc.p.s_w);
  const uint padded = (per_residue + 7u) & ~7u;  // invocations per row and residue
  const uint e = PTN_GLOBAL_ID.x;
  const uint e_row = conv_div(e, padded), row = conv_div(e_row, pc.p.s_w);
  const uint j = e - e_row * padded, r = e_row - row * pc.p.s_w;
  if (row >= pc.p.batch * pc.p.large_c * pc.p.large_d) return;
  const uint row_c = conv_div(row, pc.p.large_d), ld = row - row_c * pc.p.large_d;
  const uint b = conv_div(row_c, pc.p.large_c), lc = row_c - b * pc.p.large_c;
  const int lw = int(r + pc.p.s_w * j);
  const bool valid = j < per_residue && lw < int(pc.p.large_w);
  const ivec3 stride = ivec3(pc.p.s_d, pc.p.s_h, pc.p.s_w), pad = ivec3(pc.p.p_d, pc.p.p_h, pc.p.p_w);
  const ivec3 ksize = ivec3(pc.p.k_d, pc.p.k_h, pc.p.k_w), small = ivec3(pc.p.small_d, pc.p.small_h, pc.p.small_w);
  // Only taps t = t0 + stride * m reach l, from small position s0 - m, for m in
  // [m_begin, m_end): t < k, 0 <= s < small. Along d and h every lane has the same taps and
  // small positions; along w the same taps, and a small position of its own, read where it
  // lies inside the grid (else 0 is added), 3 taps at a time in straight-line code.
  ivec3 s0 = conv_div(ivec3(ld, 0, lw) + pad, stride);
  ivec3 t0 = ivec3(ld, 0, lw) + pad - s0 * stride;
  const ivec3 taps = conv_div(ksize - t0 + stride - 1, stride);
  const int md_end = min(taps.x, s0.x + 1), md_begin = max(s0.x - small.x + 1, 0);
  const int mw_end = min(taps.z, s0.z + 1);
  const uint base = lc * T * N + b * S;
  const int last_tap = int(T) - 1;
  const float bias_value = conv_adds_bias() ? bias[lc] : 0.0;
  uint i = ((b + pc.p.batch_begin) * pc.p.large_c + lc) * conv_large_size() + ld * pc.p.large_h * pc.p.large_w + uint(lw);
  for (uint lh = 0; lh < pc.p.large_h; ++lh, i += pc.p.large_w) {
    const int mh_end = min(conv_div(ksize.y - t0.y + stride.y - 1, stride.y), s0.y + 1);
    const int mh_begin = max(s0.y - small.y + 1, 0);
    float acc = 0.0;
    for (int md = md_begin; md < md_end; ++md) {
      const int td = t0.x + md * stride.x, sd = s0.x - md;
      for (int mh = mh_begin; mh < mh_end; ++mh) {
        const int th = t0.y + mh * stride.y, sh = s0.y - mh;
        const int row_s = (sd * small.y + sh) * small.z, row_t = (td * ksize.y + th) * ksize.z;
        for (int mw = 0; mw < mw_end; mw += 3) {
          for (int u = 0; u < 3; ++u) {
            const int tw = t0.z + (mw + u) * stride.z, sw = s0.z - mw - u;
            const bool inside = mw + u < mw_end && sw < small.z;
            const uint at = uint(min(row_t + tw, last_tap)) * N + uint(row_s + clamp(sw, 0, small.z - 1));
            const float v = PTN_READ(col, base + at);
            acc += inside ? v : 0.0;
          }
        }
      }
    }
    if (valid)
      large[i] = conv_output(acc, conv_accumulates() ? large[i] : 0.0, bias_value);
    // The next l_h: its tap along h one further, wrapping into the next small position.
    t0.y += 1;
    if (t0.y == stride.y) {
      t0.y = 0;
      s0.y += 1;
    }
  }
}
