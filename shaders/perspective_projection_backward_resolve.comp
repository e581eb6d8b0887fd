#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The second pass of perspective_projection_backward (see that shader): each voxel's
// exact sums rounded to a float once; grad_volume = (or +=) it. A stream kernel
// (stream.glsl) over the voxels: the voxels' sums (six words each) bound as input 0, all
// the sums (for the flag after them) as input 1, grad_volume as input 2 and output 3.
// The CPU build reads the sums as rgba32ui texels, a voxel's six words in 1.5 texels,
// where the storage build's six scalar loads are each a loop over the lanes on lavapipe.
#include "kernel.glsl"
#include "stream.glsl"
#include "perspective_projection_backward.h"

PTN_PUSH(PerspectiveProjectionResolvePush)
// Per voxel six words: the positive part's 96 bits, least significant word first, then
// the negative part's.
#ifdef PTN_STREAM_CPU
layout(binding = 0, rgba32ui) uniform readonly uimageBuffer sums;
uint sum_word(uint w) { return imageLoad(sums, int(w / 4u))[w % 4u]; }
#else
layout(binding = 0) readonly buffer Sums { uint sums[]; };
uint sum_word(uint w) { return sums[w]; }
#endif
// All the sums and after them one word, set when a gradient was not finite.
layout(binding = 1) readonly buffer Flag { uint flag[]; };
PTN_STREAM_IN(2, grad_in);
PTN_STREAM_OUT(3, grad_volume);

const float kTwo32 = 4294967296.0;

// The float nearest pos - neg: NaN where a gradient was not finite or a top word
// reached bit 31 (the sum overflowed).
float rounded(uvec3 pos, uvec3 neg, bool not_finite) {
  if (not_finite || ((pos.z | neg.z) & 0x80000000u) != 0u) return uintBitsToFloat(0x7fc00000u);
  // pos - neg exactly (with borrows), as sign and magnitude, then rounded to float.
  const bool negative = pos.z != neg.z ? pos.z < neg.z : pos.y != neg.y ? pos.y < neg.y : pos.x < neg.x;
  const uvec3 a = negative ? neg : pos, b = negative ? pos : neg;
  uint borrow0, borrow1, borrow2;
  const uint d0 = usubBorrow(a.x, b.x, borrow0);
  const uint d1 = usubBorrow(usubBorrow(a.y, b.y, borrow1), borrow0, borrow2);
  const uint d2 = a.z - b.z - borrow1 - borrow2;
  const float m = float(d2) + (float(d1) + float(d0) / kTwo32) / kTwo32;
  return negative ? -m : m;
}

bool not_finite() { return flag[pc.p.flag_word] != 0u; }

// Voxels 4t .. 4t + 3: words 24t .. 24t + 23.
vec4 value4(uint t) {
  uint w[24];
#ifdef PTN_STREAM_CPU
  [[unroll]] for (uint q = 0; q < 6u; ++q) {
    const uvec4 v = imageLoad(sums, int(6u * t + q));
    [[unroll]] for (uint i = 0; i < 4u; ++i) w[4u * q + i] = v[i];
  }
#else
  [[unroll]] for (uint i = 0; i < 24u; ++i) w[i] = sums[24u * t + i];
#endif
  const bool nan = not_finite();
  vec4 r;
  [[unroll]] for (uint v = 0; v < 4u; ++v)
    r[v] = rounded(uvec3(w[6u * v], w[6u * v + 1u], w[6u * v + 2u]),
                   uvec3(w[6u * v + 3u], w[6u * v + 4u], w[6u * v + 5u]), nan);
  return pc.p.accumulate != 0u ? PTN_LOAD4(grad_in, t) + r : r;
}
float value1(uint e) {
  const float r = rounded(uvec3(sum_word(6u * e), sum_word(6u * e + 1u), sum_word(6u * e + 2u)),
                          uvec3(sum_word(6u * e + 3u), sum_word(6u * e + 4u), sum_word(6u * e + 5u)), not_finite());
  return pc.p.accumulate != 0u ? PTN_LOAD1(grad_in, e) + r : r;
}
PTN_STREAM_MAIN(grad_volume)
