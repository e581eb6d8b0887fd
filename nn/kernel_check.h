// The --check mode of ptn-selfcheck: every kernel and direction run on the device
// at small awkward shapes and compared with its CPU reference, so a user can see
// that a new GPU or driver computes what the tests computed on lavapipe.
#pragma once

#include <string>
#include <vector>

#include "runtime/context.h"

namespace ptn::nn {

struct KernelCheck {
  std::string kernel;   // "conv2d_backward_data", ...
  std::string variant;  // "lanes", "tiled", or "" where there is one
  double error = 0;     // relative L2 error against the double-precision reference
  double tolerance = 0;
  bool passed() const { return error <= tolerance; }
};

// Deterministic pseudo-random floats in [lo, hi) from std::mt19937(seed), for the checks and
// the tests: the values std::uniform_real_distribution<float> gives with libstdc++, at a
// fraction of the cost (its logarithm per value was a third of some sanitizer-build tests).
std::vector<float> random_floats(std::size_t n, std::uint32_t seed, float lo = -1.0f, float hi = 1.0f);

// Relative L2 error of a device result against a double-precision reference.
double relative_l2_error(const std::vector<float>& got, const std::vector<double>& want);

// Runs every check; each uses a graph of its own.
std::vector<KernelCheck> check_kernels(rt::Context& context);

}  // namespace ptn::nn
