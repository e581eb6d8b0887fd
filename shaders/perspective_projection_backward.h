// Push constants of perspective_projection_backward.comp (both passes): the grid
// of the forward pass, the number of objects, and whether to add to the volume
// gradient instead of overwriting it.
#ifndef PTN_PERSPECTIVE_PROJECTION_BACKWARD_H
#define PTN_PERSPECTIVE_PROJECTION_BACKWARD_H
#include "perspective_projection_forward.h"
PTN_SHADER_NAMESPACE_BEGIN
struct PerspectiveProjectionBackwardPush {
  PerspectiveGrid grid;
  uint objects;     // B
  uint accumulate;  // 0: grad_volume = gradient; 1: grad_volume += gradient
};
PTN_SHADER_NAMESPACE_END
#endif
