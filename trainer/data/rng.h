// The data pipeline's random numbers and hashes are the project's (nn/rng.h).
#pragma once

#include "nn/rng.h"

namespace ptn::data {

using nn::fnv1a64;
using nn::Rng;

}  // namespace ptn::data
