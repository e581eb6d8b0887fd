// Push constants of concat_forward.comp and concat_backward.comp: concatenation of
// row-major matrices along the feature axis, x1 [B, A] and x2 [B, C] -> y [B, A + C],
//   y[b][j] = x1[b][j] (j < A),  y[b][A + j] = x2[b][j]                 (forward)
//   dx[b][j] (+)= dy[b][offset + j]  (dx1: offset 0, width A; dx2: offset A, width C)
// counted in units of 4 floats (kWide: A and C multiples of 4) or of one float.
#ifndef PTN_CONCAT_H
#define PTN_CONCAT_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ConcatPush {
  uint count;   // units of y
  uint first;   // units of x1 (B A): invocations below it copy x1, the others x2
  uint width1;  // A, in units
  uint width2;  // C, in units
  uint stride;  // invocations in the dispatch: each takes units t, t + stride, ...
};

struct ConcatBackwardPush {
  uint count;   // units of dx
  uint width;   // units in a row of dx (A or C)
  uint row;     // units in a row of dy (A + C)
  uint offset;  // units before dx's columns in a row of dy (0 or A)
  uint stride;  // invocations in the dispatch
};
PTN_SHADER_NAMESPACE_END
#endif
