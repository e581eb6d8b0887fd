// The --check mode of ptn-selfcheck: every kernel and direction run on the device
// at small awkward shapes and compared with its CPU reference, so a user can see
// that a new GPU or driver computes what the tests computed on lavapipe.
#pragma once

#include <string>
#include <vector>

#include "runtime/context.h"

namespace ptn::nn {

struct KernelCheck {
  std::string kernel;    // "conv2d_backward_data", ...
  std::string variant;   // "lanes", "tiled", or "" where there is one
  double error = 0;      // relative L2 error against the double-precision reference
  double tolerance = 0;
  bool passed() const { return error <= tolerance; }
};

// Relative L2 error of a device result against a double-precision reference.
double relative_l2_error(const std::vector<float>& got, const std::vector<double>& want);

// Runs every check; each uses a graph of its own.
std::vector<KernelCheck> check_kernels(rt::Context& context);

}  // namespace ptn::nn
