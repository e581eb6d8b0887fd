#version 450
#extension GL_GOOGLE_include_directive : require
#ifdef PTN_TEXEL_INPUTS
#extension GL_ARB_gpu_shader_int64 : require
#endif
// y[b][s][c] = x[b][c][s] (channels_last.h); x is read as r32f texels where it fits one
// (the _texel build, shaders/inputs.glsl), whose stores of 8 channels are u64vec4s:
// lavapipe stores component by component and lane by lane, so 8-byte components halve
// the store's cost per byte.
#include "kernel.glsl"
#include "inputs.glsl"
#include "channels_last.h"

layout(constant_id = 3) const uint kGroup = 1;  // channels an invocation: 1, 4 or (texel build) 8
PTN_PUSH(ChannelsLastPush)
PTN_INPUT(0, x);
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };
#ifdef PTN_TEXEL_INPUTS
layout(binding = 1) writeonly buffer Y8 { u64vec4 y8[]; };
uint64_t pack2(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }
#endif

void main() {
  const uvec3 id = PTN_GLOBAL_ID;
  const uint S = pc.p.positions, C = pc.p.channels, s = id.x, u = id.y, b = id.z;
  if (s >= S) return;
  const uint at = (b * C + kGroup * u) * S + s, to = (b * S + s) * (C / kGroup) + u;
  if (kGroup == 1) {
    y[(b * S + s) * C + u] = PTN_READ(x, at);
  } else if (kGroup == 4) {
    y4[to] = vec4(PTN_READ(x, at), PTN_READ(x, at + S), PTN_READ(x, at + 2u * S), PTN_READ(x, at + 3u * S));
  } else {
#ifdef PTN_TEXEL_INPUTS
    float v[8];
    for (uint i = 0; i < 8u; ++i) v[i] = PTN_READ(x, at + i * S);
    y8[to] = u64vec4(pack2(v[0], v[1]), pack2(v[2], v[3]), pack2(v[4], v[5]), pack2(v[6], v[7]));
#endif
  }
}
