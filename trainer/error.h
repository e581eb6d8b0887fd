// The programs' error types, one per library (data, checkpoint, export, infer): what() is
// one line naming the file or input and the cause, which the programs print as "error: ...".
// The tag makes each library's errors a type of its own, to catch apart.
#pragma once

#include <stdexcept>

namespace ptn {

template <class Library>
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptn
