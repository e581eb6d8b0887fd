#version 450
#extension GL_GOOGLE_include_directive : require
// large[b][lc][l] = act(bias[lc] + sum over taps and small positions s with
// s*stride - pad + tap = l of col[(lc, tap)][(b, s)]), in a fixed order: a gather,
// so the sum is deterministic. One invocation per large element of the objects
// batch_begin.. (the column buffer holds only theirs).
//
// Invocations are ordered so that neighbours share the taps that reach them: consecutive
// ones take the outputs l_w = r, r + S, r + 2S, ... (S the w stride) of one row (b, lc, l_d,
// l_h) and residue r, padded to a multiple of 8 per row and residue. Their taps are then
// the same, the loops' trip counts uniform, and the column entries they read consecutive
// (one gather for all lanes where col is a texel buffer, PTN_TEXEL_INPUTS). Before, with
// neighbours along w, lanes took different taps and lavapipe looped over them one by one:
// deconv2's col2im took 203 ms of the paper-size step on a family-25 host.
#include "kernel.glsl"
#include "inputs.glsl"
#include "conv_common.glsl"

PTN_INPUT(0, col);
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Out { float large[]; };

void main() {
  const uint S = conv_small_size(), T = conv_taps(), N = pc.p.batch * S;
  const uint per_residue = (pc.p.large_w + pc.p.s_w - 1) / pc.p.s_w;
  const uint padded = (per_residue + 7u) & ~7u;  // invocations per row and residue
  const uint e = PTN_GLOBAL_ID.x;
  const uint j = e % padded, r = (e / padded) % pc.p.s_w, row = e / (padded * pc.p.s_w);
  if (row >= pc.p.batch * pc.p.large_c * pc.p.large_d * pc.p.large_h) return;
  const uint lh = row % pc.p.large_h, ld = (row / pc.p.large_h) % pc.p.large_d;
  const uint lc = (row / (pc.p.large_h * pc.p.large_d)) % pc.p.large_c, b = row / (pc.p.large_h * pc.p.large_d * pc.p.large_c);
  const int lw = int(r + pc.p.s_w * j);
  const bool valid = j < per_residue && lw < int(pc.p.large_w);
  const ivec3 stride = ivec3(pc.p.s_d, pc.p.s_h, pc.p.s_w), pad = ivec3(pc.p.p_d, pc.p.p_h, pc.p.p_w);
  const ivec3 ksize = ivec3(pc.p.k_d, pc.p.k_h, pc.p.k_w), small = ivec3(pc.p.small_d, pc.p.small_h, pc.p.small_w);
  const ivec3 lp = ivec3(ld, lh, lw) + pad;
  float acc = 0.0;
  // Only taps with (l + pad - tap) divisible by the stride reach l; each step of a tap by
  // the stride moves the small position back by one, so no division runs inside the loops
  // (lavapipe divides once per lane). Along d and h every lane has the same taps and small
  // positions; along w the same taps, and a small position of its own, read where it lies
  // inside the grid (else 0 is added) so that no branch depends on the lane.
  const ivec3 t0 = lp % stride, s0 = (lp - t0) / stride;
  const uint base = lc * T * N + b * S;
  for (int td = t0.x, sd = s0.x; td < ksize.x; td += stride.x, --sd) {
    if (sd < 0) break;
    if (sd >= small.x) continue;
    for (int th = t0.y, sh = s0.y; th < ksize.y; th += stride.y, --sh) {
      if (sh < 0) break;
      if (sh >= small.y) continue;
      const uint row_s = uint(sd * small.y + sh) * uint(small.z), row_t = uint(td * ksize.y + th) * uint(ksize.z);
      for (int tw = t0.z, sw = s0.z; tw < ksize.z; tw += stride.z, --sw) {
        const bool inside = sw >= 0 && sw < small.z;
        const float v = PTN_READ(col, base + (row_t + uint(tw)) * N + row_s + uint(clamp(sw, 0, small.z - 1)));
        acc += inside ? v : 0.0;
      }
    }
  }
  if (!valid) return;
  const uint i = ((b + pc.p.batch_begin) * pc.p.large_c + lc) * conv_large_size() +
                 (ld * pc.p.large_h + lh) * pc.p.large_w + uint(lw);
  large[i] = conv_output(acc, (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? large[i] : 0.0,
                         (pc.p.flags & CONV_FLAG_BIAS) != 0 ? bias[lc] : 0.0);
}
