// Activation functions and their derivatives, shared by activation_forward.comp,
// activation_backward.comp and every kernel that fuses an activation (conv, linear).
//
// Convention: a kernel applying an activation declares
//   layout(constant_id = N) const uint kActivation = 0u;  // a kActivation* value
// (N: its first free id, named in its header; 3 in activation_*.comp), its launcher
// sets it from nn::Activation (nn::activation_constant), and it calls
// activation_apply(kActivation, x) / activation_grad(kActivation, y) on a float or a
// vec4; with a specialization constant the branches fold away at pipeline creation.
#ifndef PTN_ACTIVATION_GLSL
#define PTN_ACTIVATION_GLSL
#include "activation.h"

// f(x), per component.
vec4 activation_apply(uint kind, vec4 x) {
  if (kind == kActivationRelu) return mix(vec4(0.0), x, greaterThan(x, vec4(0.0)));
  if (kind == kActivationSigmoid) return 1.0 / (1.0 + exp(-x));  // exp overflow gives 0, not NaN
  if (kind == kActivationTanh) {
    // From exp(-2|x|) <= 1, so large |x| gives +-1 rather than inf/inf.
    const vec4 t = exp(-2.0 * abs(x));
    return sign(x) * ((1.0 - t) / (1.0 + t));
  }
  return x;
}

// f'(x) written in terms of the output y = f(x), which is what a backward pass keeps.
vec4 activation_grad(uint kind, vec4 y) {
  if (kind == kActivationRelu) return vec4(greaterThan(y, vec4(0.0)));
  if (kind == kActivationSigmoid) return y * (1.0 - y);
  if (kind == kActivationTanh) return 1.0 - y * y;
  return vec4(1.0);
}

// The same on one float (compilers drop the unused components).
float activation_apply(uint kind, float x) { return activation_apply(kind, vec4(x)).x; }
float activation_grad(uint kind, float y) { return activation_grad(kind, vec4(y)).x; }

#endif
