// The encoder pre-training loop behind ptn-pretrain (docs/training.md, "Encoder
// pre-training"): the curriculum's stages one after the other, each a RotatorModel unrolled
// over its turns and one recorded PretrainStep graph, starting from the previous stage's
// weights with Adam's moments afresh; checkpoints, log.jsonl, loss.png and a strip PNG per
// stage in the run directory; --resume in the middle of a stage or between stages.
#pragma once

#include <filesystem>

#include "runtime/context.h"
#include "trainer/pretrain/options.h"

namespace ptn::pretrain {

// Runs (or, with resume, continues) the run in `run_dir`; returns the exit status
// (0, 130 when interrupted, 1 when the weights or the loss turned NaN or Inf).
int pretrain(rt::Context& context, PretrainOptions options, const std::filesystem::path& run_dir, bool resume);

}  // namespace ptn::pretrain
