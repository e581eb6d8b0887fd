#version 450
#extension GL_GOOGLE_include_directive : require
// y[b][s][c] = x[b][c][s] (channels_last.h); x is read as r32f texels where it fits one
// (the _texel build, shaders/inputs.glsl).
#include "kernel.glsl"
#include "inputs.glsl"
#include "channels_last.h"

layout(constant_id = 3) const bool kWide = false;
PTN_PUSH(ChannelsLastPush)
PTN_INPUT(0, x);
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };

void main() {
  const uvec3 id = PTN_GLOBAL_ID;
  const uint S = pc.p.positions, C = pc.p.channels, s = id.x, u = id.y, b = id.z;
  if (s >= S) return;
  const uint at = (b * C + (kWide ? 4u * u : u)) * S + s;
  if (kWide) {
    y4[(b * S + s) * (C / 4u) + u] =
        vec4(PTN_READ(x, at), PTN_READ(x, at + S), PTN_READ(x, at + 2u * S), PTN_READ(x, at + 3u * S));
  } else {
    y[(b * S + s) * C + u] = PTN_READ(x, at);
  }
}
