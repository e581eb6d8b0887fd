#version 450
#extension GL_GOOGLE_include_directive : require
// One partial sum per workgroup: subgroupAdd within each subgroup, then the
// subgroup sums through shared memory. The subgroup size is the device's
// (gl_SubgroupSize); kSubgroupSlots = workgroup size / smallest subgroup size.
// The order of additions is fixed for a device and workgroup size, so results
// are bit-identical run after run.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "kernel.glsl"
#include "reduce_sum.h"

layout(constant_id = 3) const uint kSubgroupSlots = 64;

PTN_PUSH(ReduceSumPush)
layout(binding = 0) readonly buffer In { float x[]; };
layout(binding = 1) writeonly buffer Out { float partial[]; };

shared float subgroup_sums[kSubgroupSlots];

void main() {
  const uint i = PTN_GLOBAL_ID.x;
  const float v = i < pc.p.count ? x[i] : 0.0;
  const float s = subgroupAdd(v);
  if (subgroupElect()) subgroup_sums[gl_SubgroupID] = s;
  barrier();
  if (gl_SubgroupID == 0) {
    float t = 0.0;
    for (uint k = gl_SubgroupInvocationID; k < gl_NumSubgroups; k += gl_SubgroupSize) t += subgroup_sums[k];
    t = subgroupAdd(t);
    if (subgroupElect()) partial[PTN_GROUP_ID.x] = t;
  }
}
