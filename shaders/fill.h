// Push constants of fill.comp: y[i] = value for i < count.
#ifndef PTN_FILL_H
#define PTN_FILL_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct FillPush {
  uint count;
  float value;
};
PTN_SHADER_NAMESPACE_END
#endif
