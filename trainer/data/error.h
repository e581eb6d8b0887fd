// Errors of the data pipeline: bad input (a mesh, a dataset, a directory) or a failed write.
#pragma once

#include "trainer/error.h"

namespace ptn::data {

struct DataErrorTag;
using DataError = Error<DataErrorTag>;

}  // namespace ptn::data
