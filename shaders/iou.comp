#version 450
#extension GL_GOOGLE_include_directive : require
// Intersection over union per instance (see iou.h): one workgroup per instance, each
// invocation counting a strided share of its elements, the counts summed as integers
// in shared memory, so the result does not depend on the order of the additions.
#include "kernel.glsl"
#include "iou.h"

PTN_PUSH(IouPush)
layout(binding = 0) readonly buffer Pred { float pred[]; };
layout(binding = 1) readonly buffer Truth { float truth[]; };
layout(binding = 2) writeonly buffer Iou { float iou[]; };
layout(binding = 3) writeonly buffer Counts { uvec2 counts[]; };  // (I, U) per instance

shared uint intersection;
shared uint union_;

void main() {
  const uint n = PTN_GROUP_ID.x;
  if (gl_LocalInvocationIndex == 0) {
    intersection = 0;
    union_ = 0;
  }
  barrier();
  uint a = 0, u = 0;
  for (uint i = gl_LocalInvocationIndex; i < pc.p.size; i += gl_WorkGroupSize.x) {
    const uint e = n * pc.p.size + i;
    const bool p = pred[e] > pc.p.threshold, t = truth[e] > 0.5;
    a += uint(p && t);
    u += uint(p || t);
  }
  atomicAdd(intersection, a);
  atomicAdd(union_, u);
  barrier();
  if (gl_LocalInvocationIndex == 0) {
    counts[n] = uvec2(intersection, union_);
    iou[n] = union_ == 0 ? 1.0 : float(intersection) / float(union_);
  }
}
