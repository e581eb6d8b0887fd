// Errors of the data pipeline: one line naming the file and the cause.
#pragma once

#include <stdexcept>

namespace ptn::data {

// Bad input (a mesh, a dataset, a directory) or a failed write; what() is one line.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptn::data
