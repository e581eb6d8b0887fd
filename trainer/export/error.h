// Errors of the exporters and plots: one line naming the file (or plot) and the cause.
#pragma once

#include <stdexcept>

namespace ptn::out {

// A bad argument, a malformed file or a failed write; what() is one line.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptn::out
