// The message of the DataError a call throws, for tests that check what a user reads.
#pragma once

#include <string>

#include "trainer/data/error.h"

namespace ptn::data {

// Runs f and returns the DataError's message, or "" if nothing was thrown.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ptn::data
