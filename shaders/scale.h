// Push constants of scale.comp: y[i] = alpha * x[i] for i < count.
#ifndef PTN_SCALE_H
#define PTN_SCALE_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ScalePush {
  uint count;
  float alpha;
};
PTN_SHADER_NAMESPACE_END
#endif
