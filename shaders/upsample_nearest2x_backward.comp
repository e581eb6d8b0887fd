#version 450
#extension GL_GOOGLE_include_directive : require
// dx (+)= the sums of dy over the 2x2 blocks that upsample_nearest2x_forward copied each
// x into (upsample_nearest2x.h): 4 vec4 loads for a vec4 of dx (kWide), else 2 vec2s for
// a float. Both add in the same order, (top + bottom) per column, then left + right.
#include "kernel.glsl"
#include "upsample_nearest2x.h"

layout(constant_id = 3) const bool kWide = false;
layout(constant_id = 4) const bool kAccumulate = false;
PTN_PUSH(UpsampleNearest2xPush)
layout(binding = 0) readonly buffer Dy2 { vec2 dy2[]; };
layout(binding = 0) readonly buffer Dy4 { vec4 dy4[]; };
layout(binding = 1) buffer Dx { float dx[]; };  // read only with kAccumulate
layout(binding = 1) buffer Dx4 { vec4 dx4[]; };

void main() {
  const uint w = pc.p.width;
  for (uint t = PTN_GLOBAL_ID.x; t < pc.p.count; t += pc.p.stride) {
    if (kWide) {
      const uint r = t / (w / 4u), o = r * w + 2u * (t % (w / 4u));
      const vec4 lo = dy4[o] + dy4[o + w / 2u], hi = dy4[o + 1u] + dy4[o + w / 2u + 1u];
      const vec4 s = vec4(lo.xz + lo.yw, hi.xz + hi.yw);
      dx4[t] = kAccumulate ? dx4[t] + s : s;
    } else {
      const uint o = 2u * (t / w) * w + t % w;
      const vec2 c = dy2[o] + dy2[o + w];
      const float s = c.x + c.y;
      dx[t] = kAccumulate ? dx[t] + s : s;
    }
  }
}
