// Errors of checkpoint reading and writing: one line naming the file and the cause.
#pragma once

#include <stdexcept>

namespace ptn::ckpt {

// A malformed or unreadable checkpoint, a bad tensor, or a failed write; what() is one line.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptn::ckpt
