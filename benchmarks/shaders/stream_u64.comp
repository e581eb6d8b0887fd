#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
// y = 2 x, x read as rgba32f texels, y stored as 64-bit words (BM_Stream), by kMode:
// 0: one texel and one u64vec2 per invocation; 1: two texels and one u64vec4 (the CPU
// build of shaders/stream.glsl); 2: the u64vec4 stores alone; 3: the texel loads alone.
#include "kernel.glsl"
layout(constant_id = 3) const uint kMode = 1;
PTN_PUSH_NONE
layout(binding = 0, rgba32f) uniform readonly imageBuffer x;
layout(binding = 1) writeonly buffer Y2 { u64vec2 y2[]; };
layout(binding = 1) writeonly buffer Y4 { u64vec4 y4[]; };
uint64_t pack(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }
void main() {
  const uint i = PTN_GLOBAL_ID.x;
  if (kMode == 0) {
    const vec4 v = 2.0 * imageLoad(x, int(i));
    y2[i] = u64vec2(pack(v.x, v.y), pack(v.z, v.w));
    return;
  }
  vec4 v, w;
  if (kMode == 2) {
    v = vec4(i, i + 1, i + 2, i + 3);
    w = v + 4.0;
  } else {
    v = 2.0 * imageLoad(x, int(2 * i));
    w = 2.0 * imageLoad(x, int(2 * i + 1));
  }
  if (kMode != 3 || v.x + w.x == 12345.0)  // mode 3 stores (almost) nothing
    y4[i] = u64vec4(pack(v.x, v.y), pack(v.z, v.w), pack(w.x, w.y), pack(w.z, w.w));
}
