// Errors of prediction and evaluation: a missing or unusable checkpoint, dataset or input, or a bad argument.
#pragma once

#include "trainer/error.h"

namespace ptn::infer {

struct InferErrorTag;
using InferError = Error<InferErrorTag>;

}  // namespace ptn::infer
