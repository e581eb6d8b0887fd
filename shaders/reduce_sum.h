// Push constants of reduce_sum.comp: out = sum of x[0 .. count), by `groups` workgroups
// of G = workgroup size x 4 x vec4s per invocation floats each.
#ifndef PTN_REDUCE_SUM_H
#define PTN_REDUCE_SUM_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ReduceSumPush {
  uint count;
  uint groups;
};
PTN_SHADER_NAMESPACE_END
#endif
