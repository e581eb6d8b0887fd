#version 450
#extension GL_GOOGLE_include_directive : require
// z = x1 (outer) x2 per batch entry (outer_product.h); invocation (i, b) writes the J
// floats of row i of entry b. x2's reads are the same for the whole workgroup.
#include "kernel.glsl"
#include "outer_product.h"

PTN_PUSH(OuterProductForwardPush)
layout(binding = 0) readonly buffer X1 { float x1[]; };
layout(binding = 1) readonly buffer X2 { float x2[]; };
layout(binding = 2) writeonly buffer Z { float z[]; };

void main() {
  const uint i = PTN_GLOBAL_ID.x, b = PTN_GROUP_ID.y;
  if (i >= pc.p.rows) return;
  const uint row = b * pc.p.rows + i;
  const float a = x1[row];
  for (uint j = 0u; j < pc.p.cols; ++j) z[row * pc.p.cols + j] = a * x2[b * pc.p.cols + j];
}
