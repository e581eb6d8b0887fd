// The fused activations of the forward kernels, in double precision, for CPU references.
#pragma once

#include <cmath>

#include "nn/conv_gemm.h"

namespace ptn::nn {

inline double activation_reference(FusedActivation a, double x) {
  switch (a) {
    case FusedActivation::Relu: return x > 0 ? x : 0;
    case FusedActivation::Sigmoid: return 1 / (1 + std::exp(-x));
    case FusedActivation::Tanh: return std::tanh(x);
    default: return x;
  }
}

}  // namespace ptn::nn
