#version 450
#extension GL_GOOGLE_include_directive : require
// large[b][lc][l] = act(bias[lc] + sum over taps and small positions s with
// s*stride - pad + tap = l of col[(lc, tap)][(b, s)]), in a fixed order: a gather,
// so the sum is deterministic. One invocation per large element of the objects
// batch_begin.. (the column buffer holds only theirs).
#include "kernel.glsl"
#include "conv_common.glsl"

layout(binding = 0) readonly buffer Col { float col[]; };
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Out { float large[]; };

void main() {
  const uint e = PTN_GLOBAL_ID.x, L = conv_large_size(), S = conv_small_size(), T = conv_taps();
  if (e >= pc.p.batch * pc.p.large_c * L) return;
  const uint b = e / (pc.p.large_c * L), lc = (e / L) % pc.p.large_c;
  const ivec3 l = ivec3(conv_unflatten(e % L, pc.p.large_h, pc.p.large_w));
  const ivec3 stride = ivec3(pc.p.s_d, pc.p.s_h, pc.p.s_w), pad = ivec3(pc.p.p_d, pc.p.p_h, pc.p.p_w);
  const ivec3 ksize = ivec3(pc.p.k_d, pc.p.k_h, pc.p.k_w), small = ivec3(pc.p.small_d, pc.p.small_h, pc.p.small_w);
  const ivec3 lp = l + pad;
  const uint N = pc.p.batch * S;
  float acc = 0.0;
  // Only taps with (l + pad - tap) divisible by the stride reach l; each step of a tap by
  // the stride moves the small position back by one, so no division runs inside the loops
  // (lavapipe divides once per lane).
  const ivec3 t0 = lp % stride, s0 = (lp - t0) / stride;
  for (int td = t0.x, sd = s0.x; td < ksize.x; td += stride.x, --sd) {
    if (sd < 0) break;
    if (sd >= small.x) continue;
    for (int th = t0.y, sh = s0.y; th < ksize.y; th += stride.y, --sh) {
      if (sh < 0) break;
      if (sh >= small.y) continue;
      for (int tw = t0.z, sw = s0.z; tw < ksize.z; tw += stride.z, --sw) {
        if (sw < 0) break;
        if (sw >= small.z) continue;
        const uint tap = uint((td * ksize.y + th) * ksize.z + tw);
        const uint s = uint((sd * small.y + sh) * small.z + sw);
        acc += col[(lc * T + tap) * N + b * S + s];
      }
    }
  }
  const uint i = e + pc.p.batch_begin * pc.p.large_c * L;
  large[i] = conv_output(acc, (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0 ? large[i] : 0.0,
                         (pc.p.flags & CONV_FLAG_BIAS) != 0 ? bias[lc] : 0.0);
}
