// Push constants of perspective_projection_forward.comp, and the sampling geometry
// it shares with perspective_projection_backward.comp (GLSL only), so that both
// compute every sample point with the same operations (docs/camera.md).
#ifndef PTN_PERSPECTIVE_PROJECTION_FORWARD_H
#define PTN_PERSPECTIVE_PROJECTION_FORWARD_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
// Volumes [B, 1, depth, height, width]; K cameras per object, row-major 4x4
// inverse camera matrices [B * K][16]; images [B, K, image_height, image_width]
// with `samples` depths, sample k at disparity disparity_far + k * disparity_step.
struct PerspectiveGrid {
  uint views;
  uint depth;
  uint height;
  uint width;
  uint samples;
  uint image_height;
  uint image_width;
  float disparity_far;
  float disparity_step;
};
struct PerspectiveProjectionForwardPush {
  PerspectiveGrid grid;
};
PTN_SHADER_NAMESPACE_END

#ifndef __cplusplus
// The pixel of this invocation: workgroups of 2^m invocations cover tiles of
// 2^ceil(m/2) x 2^floor(m/2) pixels in Z order, so that any subgroup (whatever its
// size) holds a compact block of pixels whose rays are alike. Returns (row, column).
uvec2 perspective_pixel(PerspectiveGrid g, uint tile, uint local) {
  const uint m = findMSB(gl_WorkGroupSize.x);
  const uint tile_w = 1u << ((m + 1u) / 2u), tile_h = 1u << (m / 2u);
  const uint tiles_x = (g.image_width + tile_w - 1u) / tile_w;
  uvec2 p = uvec2(0u);
  for (uint b = 0u; b < m; ++b) p[b & 1u] |= ((local >> b) & 1u) << (b / 2u);
  return uvec2((tile / tiles_x) * tile_h + p.y, (tile % tiles_x) * tile_w + p.x);
}

// A pixel's ray in voxel coordinates (align corners): sample k lies at
// origin + direction / disparity_k.
struct PerspectiveRay {
  vec3 origin;
  vec3 direction;
};

// rows: the first three rows of the inverse camera matrix (the last is 0 0 0 1).
PerspectiveRay perspective_ray(PerspectiveGrid g, vec4 rows[3], uint i, uint j) {
  const vec3 scale = 0.5 * vec3(float(g.depth - 1), float(g.height - 1), float(g.width - 1));
  const float y = 2.0 * float(i) / float(g.image_height - 1) - 1.0;
  const float x = 2.0 * float(j) / float(g.image_width - 1) - 1.0;
  PerspectiveRay r;
  for (int a = 0; a < 3; ++a) {
    r.origin[a] = (rows[a].w + 1.0) * scale[a];
    r.direction[a] = (rows[a].x + y * rows[a].y + x * rows[a].z) * scale[a];
  }
  return r;
}

float perspective_disparity(PerspectiveGrid g, uint k) { return g.disparity_far + float(k) * g.disparity_step; }

vec3 perspective_sample(PerspectiveGrid g, PerspectiveRay r, uint k) {
  return r.origin + r.direction / perspective_disparity(g, k);
}
#endif

#endif
