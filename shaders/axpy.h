// Push constants of axpy.comp: y[i] += alpha * x[i] for i < count.
#ifndef PTN_AXPY_H
#define PTN_AXPY_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct AxpyPush {
  uint count;
  float alpha;
};
PTN_SHADER_NAMESPACE_END
#endif
