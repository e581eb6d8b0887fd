// Push constants of upsample_nearest2x_forward.comp and upsample_nearest2x_backward.comp:
// nearest-neighbour upsampling by 2 of NCHW tensors, x [B, C, H, W] -> y [B, C, 2H, 2W].
// Taking x as its B*C*H rows r of W floats, row r of x gives rows 2r and 2r + 1 of y:
//   y[2r + a][2j + b] = x[r][j]                                  (forward, a, b in {0, 1})
//   dx[r][j] (+)= (dy[2r][2j] + dy[2r + 1][2j]) + (dy[2r][2j + 1] + dy[2r + 1][2j + 1])
// An invocation takes a unit of x (forward) or dx (backward) at a time: a vec4 of a row
// (kWide: W a multiple of 4) or one float.
#ifndef PTN_UPSAMPLE_NEAREST2X_H
#define PTN_UPSAMPLE_NEAREST2X_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct UpsampleNearest2xPush {
  uint count;   // units of x (forward) or dx (backward)
  uint width;   // W, floats in a row of x
  uint stride;  // invocations in the dispatch: each takes units t, t + stride, ...
};
PTN_SHADER_NAMESPACE_END
#endif
