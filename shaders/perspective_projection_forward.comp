#version 450
#extension GL_GOOGLE_include_directive : require
// Silhouettes: each pixel is the max over its ray's depth samples of the
// trilinearly sampled volume (zero outside), with the index of the first sample
// that attains it. One invocation per pixel; a workgroup covers a tile of one
// (object, view)'s image, so the camera is read uniformly. Sample points are
// computed here, never stored, and the K views of an object read one volume. The
// volume is read as r32f texels where it fits one (the _texel build, shaders/inputs.glsl):
// on lavapipe a gather where a storage load is a loop over the lanes.
#include "kernel.glsl"
#include "inputs.glsl"
#include "perspective_projection_forward.h"

PTN_PUSH(PerspectiveProjectionForwardPush)
PTN_INPUT(0, volume);
layout(binding = 1) readonly buffer Cameras { float cameras[]; };
layout(binding = 2) writeonly buffer Silhouettes { float silhouettes[]; };
layout(binding = 3) writeonly buffer Argmax { uint argmax[]; };

// Trilinear sample at voxel coordinates v of the volume starting at `base`, zero
// outside. Corners outside get weight 0 and a clamped address, so the eight loads
// need no branches (which a SIMD CPU would run anyway, under a mask).
float trilinear(uint base, vec3 v) {
  const PerspectiveGrid g = pc.p.grid;
  const ivec3 n = ivec3(g.depth, g.height, g.width);
  const bool inside = all(greaterThan(v, vec3(-1.0))) && all(lessThan(v, vec3(n)));
  const vec3 c = floor(clamp(v, vec3(-1.0), vec3(n)));
  const vec3 f = v - c;
  const ivec3 i0 = ivec3(c);
  const vec3 w0 = mix(vec3(0.0), 1.0 - f, greaterThanEqual(i0, ivec3(0)));
  const vec3 w1 = mix(vec3(0.0), f, lessThan(i0 + 1, n));
  const uvec3 lo = uvec3(clamp(i0, ivec3(0), n - 1));
  const uvec3 hi = uvec3(clamp(i0 + 1, ivec3(0), n - 1));
  const uint W = g.width, HW = g.height * g.width;
  const uint r00 = base + lo.x * HW + lo.y * W, r01 = base + lo.x * HW + hi.y * W;
  const uint r10 = base + hi.x * HW + lo.y * W, r11 = base + hi.x * HW + hi.y * W;
  const float s00 = w0.z * PTN_READ(volume, r00 + lo.z) + w1.z * PTN_READ(volume, r00 + hi.z);
  const float s01 = w0.z * PTN_READ(volume, r01 + lo.z) + w1.z * PTN_READ(volume, r01 + hi.z);
  const float s10 = w0.z * PTN_READ(volume, r10 + lo.z) + w1.z * PTN_READ(volume, r10 + hi.z);
  const float s11 = w0.z * PTN_READ(volume, r11 + lo.z) + w1.z * PTN_READ(volume, r11 + hi.z);
  const float value = w0.x * (w0.y * s00 + w1.y * s01) + w1.x * (w0.y * s10 + w1.y * s11);
  return inside ? value : 0.0;
}

// Narrows [lo, hi] to the k with a k + b > 0 (a sample index is a float here).
void keep_positive(float a, float b, inout float lo, inout float hi) {
  if (a > 0.0) lo = max(lo, -b / a);
  else if (a < 0.0) hi = min(hi, -b / a);
  else if (b <= 0.0) hi = -2.0;
}

void main() {
  const PerspectiveGrid g = pc.p.grid;
  const uint image = PTN_GROUP_ID.y;  // object * K + view
  // The camera is read before any branch, where a uniform read stays one read.
  vec4 rows[3];
  for (int a = 0; a < 3; ++a)
    rows[a] = vec4(cameras[16 * image + 4 * a], cameras[16 * image + 4 * a + 1], cameras[16 * image + 4 * a + 2],
                   cameras[16 * image + 4 * a + 3]);
  const uvec2 ij = perspective_pixel(g, PTN_GROUP_ID.x, gl_LocalInvocationID.x);
  if (ij.x >= g.image_height || ij.y >= g.image_width) return;
  const PerspectiveRay ray = perspective_ray(g, rows, ij.x, ij.y);

  // Samples outside the trilinear support (-1, n) per axis are exactly zero, so
  // only the k where o + d / t lies inside are visited (t = t0 + k dt > 0; times t,
  // each bound is linear in k). The bounds are widened by more than their rounding
  // error; samples visited that fall outside still read as zero.
  const vec3 n = vec3(g.depth, g.height, g.width);
  float lo = -1.0, hi = float(g.samples);
  for (int a = 0; a < 3; ++a) {
    const float below = ray.origin[a] + 1.0, above = n[a] - ray.origin[a];
    keep_positive(below * g.disparity_step, below * g.disparity_far + ray.direction[a], lo, hi);
    keep_positive(above * g.disparity_step, above * g.disparity_far - ray.direction[a], lo, hi);
  }
  const float slack = 1e-3;
  const int first = max(int(floor(clamp(lo, -1.0, float(g.samples)) - slack)) + 1, 0);
  const int last = min(int(ceil(clamp(hi, -2.0, float(g.samples)) + slack)) - 1, int(g.samples) - 1);

  // Ties go to the smallest k, as in a plain loop over all samples: a skipped
  // sample (value 0) before the range counts first, one after it last.
  const uint base = (image / g.views) * g.depth * g.height * g.width;
  float best = first > 0 || first > last ? 0.0 : uintBitsToFloat(0xff800000u);  // -inf
  uint best_k = 0;
  for (int k = first; k <= last; ++k) {
    const float v = trilinear(base, perspective_sample(g, ray, uint(k)));
    if (v > best) {
      best = v;
      best_k = uint(k);
    }
  }
  if (first <= last && last < int(g.samples) - 1 && 0.0 > best) {
    best = 0.0;
    best_k = uint(last + 1);
  }
  const uint at = (image * g.image_height + ij.x) * g.image_width + ij.y;
  silhouettes[at] = best;
  argmax[at] = best_k;
}
