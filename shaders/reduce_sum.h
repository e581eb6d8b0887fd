// Push constants of reduce_sum.comp: out[g] = sum of in[g*G .. g*G+G-1] (G = workgroup size), i < count.
#ifndef PTN_REDUCE_SUM_H
#define PTN_REDUCE_SUM_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ReduceSumPush {
  uint count;
};
PTN_SHADER_NAMESPACE_END
#endif
