#version 450
#extension GL_GOOGLE_include_directive : require
// Volume gradient of the projection: each pixel's gradient goes to its argmax
// sample, spread over that sample's eight trilinear corners.
//
// A scatter into exact integer sums, in two passes. This one, one invocation per
// pixel, adds each corner's contribution as a fixed-point number (units of
// 2^-64, 96 bits, positive and negative parts apart) with 32-bit integer atomics
// and explicit carries; then perspective_projection_backward_resolve rounds each
// sum to a float once. Integer sums do not depend on the order of the additions, so the
// result is bit-identical run after run, whatever the workgroup or subgroup size
// or the device; and every float contribution of magnitude 2^-41 or more is
// added exactly (smaller ones lose less than 2^-64).
//
// Why not a gather (each voxel visiting, view by view, the pixels whose sample
// may lie within one voxel of it, summing in a fixed order)? It is as
// deterministic, but it reads some twelve pixel records for each contribution
// that exists; at the paper's shape on lavapipe, where every such read is a
// loop over the lanes, it took 290 ms against about 10 ms for this.
#include "kernel.glsl"
#include "perspective_projection_backward.h"

PTN_PUSH(PerspectiveProjectionBackwardPush)
layout(binding = 0) readonly buffer GradSilhouettes { float grad_silhouettes[]; };
layout(binding = 1) readonly buffer Argmax { uint argmax[]; };
layout(binding = 2) readonly buffer Cameras { float cameras[]; };
// Per voxel six words: the positive part's 96 bits, least significant word first,
// then the negative part's; after all voxels, one word set when a gradient was not
// finite (or 2^31 or more). A top word reaching bit 31 means the sum overflowed.
layout(binding = 3) buffer Sums { uint sums[]; };

const float kTwo32 = 4294967296.0;

// Adds m * 2^64 (0 <= m < 2^31) to the 96-bit sum whose low word is sums[at],
// carrying by hand; zero words (most contributions span two) are not added.
void add_exact(uint at, float m) {
  // Words of m * 2^64; each step is exact, as every part holds a subset of m's 24 bits.
  const uint x2 = uint(m);
  const float r1 = (m - float(x2)) * kTwo32;
  const uint x1 = uint(r1);
  const uint x0 = uint((r1 - float(x1)) * kTwo32);
  uint carry = 0u;
  if (x0 != 0u) uaddCarry(atomicAdd(sums[at], x0), x0, carry);
  uint carry1;
  const uint y1 = uaddCarry(x1, carry, carry1);
  if (y1 != 0u) {
    uint c1;
    uaddCarry(atomicAdd(sums[at + 1u], y1), y1, c1);
    carry1 += c1;
  }
  const uint y2 = x2 + carry1;
  if (y2 != 0u) atomicAdd(sums[at + 2u], y2);
}

void main() {
  const PerspectiveGrid g = pc.p.grid;
  const uint image = PTN_GROUP_ID.y;  // object * K + view
  vec4 rows[3];  // read before any branch, where a uniform read stays one read
  for (int a = 0; a < 3; ++a)
    rows[a] = vec4(cameras[16 * image + 4 * a], cameras[16 * image + 4 * a + 1], cameras[16 * image + 4 * a + 2],
                   cameras[16 * image + 4 * a + 3]);
  const uint voxels = g.depth * g.height * g.width;
  const uvec2 ij = perspective_pixel(g, PTN_GROUP_ID.x, gl_LocalInvocationID.x);
  if (ij.x >= g.image_height || ij.y >= g.image_width) return;
  const uint p = (image * g.image_height + ij.x) * g.image_width + ij.y;
  const float grad = grad_silhouettes[p];
  if (grad == 0.0) return;
  if (!(abs(grad) < 2147483648.0)) {  // NaN, inf, or too large for the sums
    atomicOr(sums[6u * pc.p.objects * voxels], 1u);
    return;
  }
  // The forward's sample, computed by the same code.
  const vec3 s = perspective_sample(g, perspective_ray(g, rows, ij.x, ij.y), argmax[p]);
  const ivec3 n = ivec3(g.depth, g.height, g.width);
  if (any(lessThanEqual(s, vec3(-1.0))) || any(greaterThanEqual(s, vec3(n)))) return;
  const vec3 c = floor(s);
  const vec3 f = s - c;
  const ivec3 i0 = ivec3(c);
  const uint base = (image / g.views) * voxels;
  const uint half_ = grad < 0.0 ? 3u : 0u;
  for (int corner = 0; corner < 8; ++corner) {
    const ivec3 up = ivec3(corner >> 2, (corner >> 1) & 1, corner & 1);
    const ivec3 q = i0 + up;
    if (any(lessThan(q, ivec3(0))) || any(greaterThanEqual(q, n))) continue;
    const vec3 w = mix(1.0 - f, f, bvec3(up));
    add_exact(6u * (base + uint((q.x * n.y + q.y) * n.z + q.z)) + half_, abs(grad) * (w.x * (w.y * w.z)));
  }
}
