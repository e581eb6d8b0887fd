// Index math shared by the convolution kernels (see conv.h for the geometry).
#include "activation.glsl"
#include "conv.h"

PTN_PUSH(ConvPush)

uint conv_small_size() { return pc.p.small_d * pc.p.small_h * pc.p.small_w; }
uint conv_large_size() { return pc.p.large_d * pc.p.large_h * pc.p.large_w; }
uint conv_taps() { return pc.p.k_d * pc.p.k_h * pc.p.k_w; }
uint conv_col_block() { return CONV_COL_BLOCK(pc.p.k_w, pc.p.small_w); }

#define GEMM_K_BEGIN pc.p.k_begin
#define GEMM_K_END (pc.p.k_begin + pc.p.k_count)
#define GEMM_N_TILES pc.p.n_tiles

// n / d for n < 2^21 and d > 0 without an integer division, which lavapipe runs as a loop
// over the lanes: a float quotient, within 1 of n / d even at the 2.5 ulp Vulkan allows a
// division, corrected by the remainder.
uint conv_div(uint n, uint d) {
  uint q = uint((float(n) + 0.5) / float(d));
  q -= uint(q * d > n);
  q += uint((q + 1u) * d <= n);
  return q;
}
int conv_div(int n, int d) { return int(conv_div(uint(n), uint(d))); }
ivec2 conv_div(ivec2 n, ivec2 d) { return ivec2(conv_div(n.x, d.x), conv_div(n.y, d.y)); }
ivec3 conv_div(ivec3 n, ivec3 d) { return ivec3(conv_div(n.x, d.x), conv_div(n.y, d.y), conv_div(n.z, d.z)); }

// (d, h, w) of a linear position in a d x h x w grid.
uvec3 conv_unflatten(uint i, uint h, uint w) { return uvec3(i / (h * w), (i / w) % h, i % w); }

// p + (0, 0, 1) in a grid of `size`, w carrying into h and h into d; returns which of d, h, w
// wrapped to 0 (d wraps last: the whole grid was stepped through). No divisions (gemm.glsl).
bvec3 conv_step(inout ivec3 p, ivec3 size) {
  p.z += 1;
  const bool wz = p.z == size.z;
  p.z = wz ? 0 : p.z;
  p.y += wz ? 1 : 0;
  const bool wy = p.y == size.y;
  p.y = wy ? 0 : p.y;
  p.x += wy ? 1 : 0;
  const bool wx = p.x == size.x;
  p.x = wx ? 0 : p.x;
  return bvec3(wx, wy, wz);
}

// Large-side coordinates of small position s before adding the tap: s * stride - pad.
ivec3 conv_origin(ivec3 s) {
  return s * ivec3(pc.p.s_d, pc.p.s_h, pc.p.s_w) - ivec3(pc.p.p_d, pc.p.p_h, pc.p.p_w);
}

// Linear large-side index, or -1 outside the large grid.
int conv_large_index(ivec3 p) {
  if (any(lessThan(p, ivec3(0))) || any(greaterThanEqual(p, ivec3(pc.p.large_d, pc.p.large_h, pc.p.large_w))))
    return -1;
  return (p.x * int(pc.p.large_h) + p.y) * int(pc.p.large_w) + p.z;
}

