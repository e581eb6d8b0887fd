#version 450
#extension GL_GOOGLE_include_directive : require
// Intersection over union per instance (see iou.h): one workgroup per instance, each
// invocation counting a strided share of its elements, the counts summed as integers
// in shared memory, so the result does not depend on the order of the additions. The CPU
// build (stream.glsl, sizes a multiple of 4) reads 4 floats a texel: lavapipe turns each
// scalar storage load into a loop over the lanes.
#include "kernel.glsl"
#include "stream.glsl"
#include "iou.h"

PTN_PUSH(IouPush)
PTN_STREAM_IN(0, pred);
PTN_STREAM_IN(1, truth);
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
#ifdef PTN_STREAM_CPU
  for (uint i = gl_LocalInvocationIndex; i < pc.p.size / 4; i += gl_WorkGroupSize.x) {
    const uint e = n * (pc.p.size / 4) + i;
    const bvec4 p = greaterThan(PTN_LOAD4(pred, e), vec4(pc.p.threshold)), t = greaterThan(PTN_LOAD4(truth, e), vec4(0.5));
    const uvec4 both = uvec4(p) & uvec4(t), either = uvec4(p) | uvec4(t);
    a += (both.x + both.y) + (both.z + both.w);
    u += (either.x + either.y) + (either.z + either.w);
  }
#else
  for (uint i = gl_LocalInvocationIndex; i < pc.p.size; i += gl_WorkGroupSize.x) {
    const uint e = n * pc.p.size + i;
    const bool p = PTN_LOAD1(pred, e) > pc.p.threshold, t = PTN_LOAD1(truth, e) > 0.5;
    a += uint(p && t);
    u += uint(p || t);
  }
#endif
  atomicAdd(intersection, a);
  atomicAdd(union_, u);
  barrier();
  if (gl_LocalInvocationIndex == 0) {
    counts[n] = uvec2(intersection, union_);
    iou[n] = union_ == 0 ? 1.0 : float(intersection) / float(union_);
  }
}
