#version 450
#extension GL_GOOGLE_include_directive : require
// out = sum of x[0 .. count), in one dispatch. Each workgroup adds its span of
// G = workgroup size x 4 x kVec4PerInvocation floats: each invocation its vec4s in order
// (strided by the workgroup size, so neighbours read neighbours), then subgroupAdd, then
// the subgroup sums through shared memory. With several workgroups each publishes its
// partial sum and counts itself done; the one that counts last adds all partials the
// same way, in index order. The order of additions is fixed for a device and workgroup
// size, whichever workgroup finishes last, so results are bit-identical run after run.
// One pass per level of partial sums cost lavapipe a dispatch each (about 40 us).
// x is read through stream.glsl's loads: rgba32f texels in the CPU build.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "kernel.glsl"
#include "stream.glsl"
#include "reduce_sum.h"

layout(constant_id = 3) const uint kSubgroupSlots = 64;
layout(constant_id = 4) const uint kVec4PerInvocation = 1;

PTN_PUSH(ReduceSumPush)
PTN_STREAM_IN(0, x);
layout(binding = 1) writeonly buffer Out { float out_sum; };
layout(binding = 2) coherent buffer Partials { float partial[]; };  // one per workgroup
layout(binding = 3) coherent buffer Done { uint groups_done; };      // 0 between dispatches

shared float subgroup_sums[kSubgroupSlots];
shared bool last_group;

// The sum over this workgroup of every invocation's v: right in subgroup 0.
float group_total(float v) {
  const float s = subgroupAdd(v);
  barrier();  // subgroup_sums may still be read by an earlier call
  if (subgroupElect()) subgroup_sums[gl_SubgroupID] = s;
  barrier();
  float t = 0.0;
  if (gl_SubgroupID == 0) {
    for (uint k = gl_SubgroupInvocationID; k < gl_NumSubgroups; k += gl_SubgroupSize) t += subgroup_sums[k];
    t = subgroupAdd(t);
  }
  return t;
}

// This invocation's share of floats [first_vec4 * 4, n) read by LOAD4 (vec4 i) and LOAD1
// (float e): vec4s first_vec4, + workgroup size, ... while below `end_vec4`, the last
// n % 4 floats with the vec4 they would complete.
#define PTN_SHARE(LOAD4, LOAD1, n, first_vec4, end_vec4, v)                              \
  {                                                                                      \
    const uint whole = (n) / 4;                                                          \
    vec4 acc = vec4(0.0);                                                                \
    for (uint i = (first_vec4); i < (end_vec4); i += gl_WorkGroupSize.x) {               \
      if (i < whole) {                                                                   \
        acc += LOAD4(i);                                                                 \
      } else if (i == whole) {                                                           \
        for (uint e = 4 * whole; e < (n); ++e) acc.x += LOAD1(e);                        \
      }                                                                                  \
    }                                                                                    \
    v = (acc.x + acc.y) + (acc.z + acc.w);                                               \
  }
#define PTN_X4(i) PTN_LOAD4(x, i)
#define PTN_X1(e) PTN_LOAD1(x, e)
#define PTN_PARTIAL4(i) vec4(partial[4 * (i)], partial[4 * (i) + 1], partial[4 * (i) + 2], partial[4 * (i) + 3])
#define PTN_PARTIAL1(e) partial[e]

void main() {
  const uint group = PTN_GROUP_ID.x, span = gl_WorkGroupSize.x * kVec4PerInvocation;
  const uint first = group * span + gl_LocalInvocationID.x;
  float v;
  PTN_SHARE(PTN_X4, PTN_X1, pc.p.count, first, first + span, v);
  float total = group_total(v);
  if (pc.p.groups > 1) {
    if (gl_LocalInvocationIndex == 0) {
      partial[group] = total;
      memoryBarrierBuffer();  // the partial before the count
      const uint done = atomicAdd(groups_done, 1u);
      last_group = done == pc.p.groups - 1;
      if (last_group) groups_done = 0;  // for the next dispatch
    }
    barrier();
    if (!last_group) return;
    memoryBarrierBuffer();  // every partial, after the count
    const uint end = (pc.p.groups + 3) / 4 + 1;
    PTN_SHARE(PTN_PARTIAL4, PTN_PARTIAL1, pc.p.groups, gl_LocalInvocationID.x, end, v);
    total = group_total(v);
  }
  if (gl_LocalInvocationIndex == 0) out_sum = total;
}
