// Errors of checkpoint reading and writing: a malformed or unreadable checkpoint, a bad tensor or a failed write.
#pragma once

#include "trainer/error.h"

namespace ptn::ckpt {

struct CheckpointErrorTag;
using CheckpointError = Error<CheckpointErrorTag>;

}  // namespace ptn::ckpt
