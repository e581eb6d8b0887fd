// What the convolution kernels do to a sum before they store it (the GEMM kernels and
// col2im), with specialization constants the launcher sets for all parts of a launch
// (nn/conv_gemm.cpp): what a launch never needs folds away at pipeline creation, where a
// run-time choice would cost lavapipe both sides, since it runs every branch with the
// lanes masked (docs/benchmarks-history.md, twelfth round). Include after conv_common.glsl.
//   kConvAccumulates  some part adds to its output (CONV_FLAG_ACCUMULATE says which)
//   kConvBias         some part adds a bias (CONV_FLAG_BIAS says which)
//   kConvActivation   the activation the last part applies (pc.p.activation says which)
layout(constant_id = 8) const bool kConvAccumulates = false;
layout(constant_id = 9) const bool kConvBias = false;
layout(constant_id = 10) const uint kConvActivation = kActivationNone;

bool conv_accumulates() { return kConvAccumulates && (pc.p.flags & CONV_FLAG_ACCUMULATE) != 0; }
bool conv_adds_bias() { return kConvBias && (pc.p.flags & CONV_FLAG_BIAS) != 0; }

// The value a kernel writes: act(previous + acc + bias), where the caller passes
// previous = the output's value when accumulating (else 0) and bias = 0 without one.
float conv_output(float acc, float previous, float bias_value) {
  const float x = previous + acc + bias_value;
  return pc.p.activation == kActivationNone ? x : activation_apply(kConvActivation, x);
}
