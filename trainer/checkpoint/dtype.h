// The safetensors element types this project reads and writes.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ptn::ckpt {

struct DtypeInfo {
  std::string_view name;  // as spelled in the header: "F32", "U64", ...
  std::size_t size;       // bytes per element
  int order;              // the reference implementation's ordering; the writer lays data out by it
};

// The entry for `name`, or nullptr for a dtype this project does not know.
const DtypeInfo* find_dtype(std::string_view name);

// Every known dtype, space-separated, for error messages.
std::string known_dtypes();

}  // namespace ptn::ckpt
