// A training run's checkpoints: `<run_dir>/step-<8 digits>.safetensors`, and the newest one
// that is intact, for --resume.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "trainer/checkpoint/tensor.h"

namespace ptn::ckpt {

// The largest step an 8-digit name can hold.
inline constexpr std::uint64_t kMaxCheckpointStep = 99'999'999;

// `<run_dir>/step-<step, 8 digits>.safetensors`; throws when step > kMaxCheckpointStep.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::uint64_t step);

// The step in a file name of exactly that form, or nullopt (temp files, other files).
std::optional<std::uint64_t> checkpoint_step(const std::filesystem::path& file);

// The run's checkpoint files, oldest step first; empty when run_dir does not exist; throws
// when it exists but cannot be listed.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& run_dir);

struct LatestCheckpoint {
  std::optional<std::filesystem::path> path;  // the newest intact checkpoint, if any
  std::uint64_t step = 0;                     // its step
  Checkpoint checkpoint;                      // its contents, already validated
  std::vector<std::string> skipped;           // one line per newer file that failed to load, newest first
};

// The newest checkpoint that reads and validates, skipping (and reporting) broken newer ones,
// so that a resume never loads a half-written or corrupted file.
LatestCheckpoint latest_checkpoint(const std::filesystem::path& run_dir);

}  // namespace ptn::ckpt
