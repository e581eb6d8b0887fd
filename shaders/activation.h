// Push constants of activation_forward.comp and activation_backward.comp, and the
// activation kinds: the values of a kernel's kActivation specialization constant
// (see activation.glsl), mirrored by nn::Activation.
#ifndef PTN_ACTIVATION_H
#define PTN_ACTIVATION_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
const uint kActivationNone = 0u;
const uint kActivationRelu = 1u;
const uint kActivationSigmoid = 2u;
const uint kActivationTanh = 3u;

// y[i] = f(x[i]), or dx[i] = dy[i] * f'(y[i]), for i < count.
struct ActivationPush {
  uint count;
};
PTN_SHADER_NAMESPACE_END
#endif
