// Push constants of losses.comp, the squared-error losses of PTN: for object b,
// projection k and element p of a plane,
//   d = pred[b, k, p] - target[b, t, p]   (t = views[k] when gathering, else t = k)
//   grad[b, k, p] = grad_scale * d        (or += with kAccumulate)
//   term[b, k, p] = loss_scale * d * d    (summed by reduce_sum into the loss; the CPU
//                                          build writes one term per 8 elements, their sum)
#ifndef PTN_LOSSES_H
#define PTN_LOSSES_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct LossesPush {
  uint plane;        // elements per prediction: H*W (projection) or D*H*W (volume)
  uint predictions;  // K per object
  uint targets;      // target planes stored per object (V views; K without gathering)
  float grad_scale;  // lambda / (B K)
  float loss_scale;  // lambda / (2 B K)
};
PTN_SHADER_NAMESPACE_END
#endif
