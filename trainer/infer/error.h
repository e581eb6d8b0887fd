// Errors of prediction and evaluation: one line naming the file (or input) and the cause.
#pragma once

#include <stdexcept>

namespace ptn::infer {

// A missing or unusable checkpoint, dataset or input, or a bad argument; what() is one line.
class InferError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptn::infer
