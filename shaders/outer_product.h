// Push constants of outer_product_forward.comp and outer_product_backward.comp, the
// batched outer product that bilinear is built from. For batch entry b (workgroup row y),
// x1 [B, I], x2 [B, J] and z [B, I*J]:
//   forward:  z[b][i*J + j] = x1[b][i] * x2[b][j]
//   backward: dx[b][p] (+)= sum_q dz[b][p*stride_p + q*stride_q] * other[b][q], q < terms,
//             which is dx1 (p = i, other = x2, strides J, 1) or dx2 (p = j, other = x1, strides 1, J)
#ifndef PTN_OUTER_PRODUCT_H
#define PTN_OUTER_PRODUCT_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct OuterProductForwardPush {
  uint rows;  // I
  uint cols;  // J
};

struct OuterProductBackwardPush {
  uint count;     // P: floats of dx per batch entry
  uint terms;     // Q: floats of other per batch entry
  uint stride_p;  // in dz
  uint stride_q;
};
PTN_SHADER_NAMESPACE_END
#endif
