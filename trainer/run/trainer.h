// The ptn-train loop: batches in, one recorded graph per step, progress, logs,
// periodic evaluation, checkpoints, resume and a loss curve (docs/training.md).
#pragma once

#include <filesystem>

#include "runtime/context.h"
#include "trainer/dist/world.h"
#include "trainer/run/options.h"

namespace ptn::run {

// Trains into `run_dir`: a new run (the directory must hold no checkpoint yet), or,
// with resume, continues from its newest readable checkpoint with the settings stored
// there (only `steps` and `minutes` may be raised). Returns the process exit status;
// throws on errors, which the program prints as one line. With several ranks in `world`,
// each takes its share of every batch and the gradients are averaged over them before
// the update, so the replicas stay identical; rank 0 writes the run's files.
int train(rt::Context& context, const dist::World& world, TrainOptions options, const std::filesystem::path& run_dir,
          bool resume);

}  // namespace ptn::run
