// OFF text, as ptn-data meshes reads it: a mesh or a DataError, nothing else.
#include <string_view>

#include "mesh_check.h"
#include "trainer/data/error.h"
#include "trainer/data/mesh/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    ptn::fuzz::check_mesh(ptn::data::parse_off(text, "fuzz.off"));
  } catch (const ptn::data::DataError&) {
  }
  return 0;
}
