// Checkpoint files on disk: crash-safe writes and validated reads.
#pragma once

#include <filesystem>

#include "trainer/checkpoint/tensor.h"

namespace ptn::ckpt {

// Writes `c` to `<path>.tmp` in the same directory, fsyncs it, renames it over `path` and
// fsyncs the directory, so a crash leaves either the old file or the new one, never a mix.
// On failure (disk full, unwritable directory) throws, removes the temporary file and leaves
// any file at `path` untouched (unless only the final directory fsync failed).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);

// Reads and validates the whole file (parse_checkpoint); throws CheckpointError naming the file.
Checkpoint read_checkpoint(const std::filesystem::path& path);

// The temporary file write_checkpoint uses for `path`.
std::filesystem::path temp_path(const std::filesystem::path& path);

}  // namespace ptn::ckpt
