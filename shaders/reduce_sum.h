// Push constants of reduce_sum.comp: out[g] = sum of in[g*G .. g*G+G-1] for i < count,
// G = workgroup size x 4 x vec4s per invocation.
#ifndef PTN_REDUCE_SUM_H
#define PTN_REDUCE_SUM_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ReduceSumPush {
  uint count;
};
PTN_SHADER_NAMESPACE_END
#endif
