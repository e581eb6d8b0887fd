// Push constants of iou.comp: per instance n < instances, over `size` elements each,
//   I = #(pred > threshold and truth > 0.5), U = #(pred > threshold or truth > 0.5),
//   iou[n] = I / U, and 1 when U = 0 (both empty: the prediction is exactly right).
#ifndef PTN_IOU_H
#define PTN_IOU_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct IouPush {
  uint size;
  float threshold;
};
PTN_SHADER_NAMESPACE_END
#endif
