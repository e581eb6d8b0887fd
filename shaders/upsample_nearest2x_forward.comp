#version 450
#extension GL_GOOGLE_include_directive : require
// y = x upsampled by 2, nearest neighbour (upsample_nearest2x.h). lavapipe makes every
// storage-buffer access a loop over the lanes, so each invocation copies a vec4 of x into
// 4 vec4s of y (kWide), or else a float into 2 vec2s (2j is even: they are aligned).
#include "kernel.glsl"
#include "upsample_nearest2x.h"

layout(constant_id = 3) const bool kWide = false;
PTN_PUSH(UpsampleNearest2xPush)
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 0) readonly buffer X4 { vec4 x4[]; };
layout(binding = 1) writeonly buffer Y2 { vec2 y2[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };

void main() {
  const uint w = pc.p.width;
  for (uint t = PTN_GLOBAL_ID.x; t < pc.p.count; t += pc.p.stride) {
    if (kWide) {
      // vec4 q of row r: y's rows have W / 2 vec4s, row 2r starts at vec4 r W.
      const uint r = t / (w / 4u), o = r * w + 2u * (t % (w / 4u));
      const vec4 v = x4[t];
      y4[o] = v.xxyy;
      y4[o + 1u] = v.zzww;
      y4[o + w / 2u] = v.xxyy;
      y4[o + w / 2u + 1u] = v.zzww;
    } else {
      // float j of row r: y's rows have W vec2s, row 2r starts at vec2 2 r W.
      const uint o = 2u * (t / w) * w + t % w;
      const vec2 v = vec2(x[t]);
      y2[o] = v;
      y2[o + w] = v;
    }
  }
}
