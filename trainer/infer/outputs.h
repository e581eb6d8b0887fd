// Output files checked before any work: a run that would fail only when it writes its
// results fails at once instead, and never leaves some outputs new and others old.
#pragma once

#include <filesystem>
#include <vector>

namespace ptn::infer {

// Throws InferError naming the path and the cause unless every file can be written: each must
// be absent or a regular file, and its directory must accept a new file (probed by creating and
// removing one, since permission bits say nothing for root or a read-only mount).
void check_writable(const std::vector<std::filesystem::path>& files);

}  // namespace ptn::infer
