// Errors of the exporters and plots: a bad argument, a malformed file or a failed write.
#pragma once

#include "trainer/error.h"

namespace ptn::out {

struct ExportErrorTag;
using ExportError = Error<ExportErrorTag>;

}  // namespace ptn::out
