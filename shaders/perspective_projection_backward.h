// Push constants of perspective_projection_backward.comp (the scatter: the grid of the
// forward pass and the number of objects) and of its resolve pass.
#ifndef PTN_PERSPECTIVE_PROJECTION_BACKWARD_H
#define PTN_PERSPECTIVE_PROJECTION_BACKWARD_H
#include "perspective_projection_forward.h"
PTN_SHADER_NAMESPACE_BEGIN
struct PerspectiveProjectionBackwardPush {
  PerspectiveGrid grid;
  uint objects;  // B
};
struct PerspectiveProjectionResolvePush {
  uint count;       // voxels of this launch (a stream kernel's count, shaders/stream.glsl)
  uint accumulate;  // 0: grad_volume = gradient; 1: grad_volume += gradient
  uint flag_word;   // where the sums' non-finite flag is: 6 x the voxels of all objects
};
PTN_SHADER_NAMESPACE_END
#endif
