#version 450
#extension GL_GOOGLE_include_directive : require
// One partial sum per workgroup: each invocation first adds kVec4PerInvocation vec4s
// in order (strided by the workgroup size, so neighbours read neighbours), then
// subgroupAdd within each subgroup, then the subgroup sums through shared memory.
// The subgroup size is the device's (gl_SubgroupSize); kSubgroupSlots = workgroup
// size / smallest subgroup size. The order of additions is fixed for a device and
// workgroup size, so results are bit-identical run after run.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "kernel.glsl"
#include "reduce_sum.h"

layout(constant_id = 3) const uint kSubgroupSlots = 64;
layout(constant_id = 4) const uint kVec4PerInvocation = 1;

PTN_PUSH(ReduceSumPush)
layout(binding = 0) readonly buffer In { float x[]; };
layout(binding = 0) readonly buffer In4 { vec4 x4[]; };  // the same floats, four at a time
layout(binding = 1) writeonly buffer Out { float partial[]; };

shared float subgroup_sums[kSubgroupSlots];

void main() {
  const uint first = PTN_GROUP_ID.x * gl_WorkGroupSize.x * kVec4PerInvocation + gl_LocalInvocationID.x;
  const uint whole = pc.p.count / 4;
  vec4 acc = vec4(0.0);
  for (uint j = 0; j < kVec4PerInvocation; ++j) {
    const uint i = first + j * gl_WorkGroupSize.x;
    if (i < whole) {
      acc += x4[i];
    } else if (i == whole) {
      for (uint e = 4 * whole; e < pc.p.count; ++e) acc.x += x[e];  // the last count % 4 floats
    }
  }
  const float v = (acc.x + acc.y) + (acc.z + acc.w);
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
