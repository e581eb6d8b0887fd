// OBJ text, and the .mtl files it names, as ptn-data meshes reads them: a mesh or a
// DataError, nothing else. The OBJ parser refuses NUL bytes, so the input is split at the
// first one: before it the OBJ text; after it, when present, the bytes of "m.mtl" in the
// OBJ's folder (write `mtllib m.mtl` to use it).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "mesh_check.h"
#include "trainer/data/error.h"
#include "trainer/data/mesh/mesh_io.h"
#include "trainer/data/mesh/obj_detail.h"

namespace {

// One folder for the whole run, removed at exit.
const std::filesystem::path& mtl_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "ptn_obj_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    std::atexit([] { std::filesystem::remove_all(mtl_dir()); });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  try {
    if (nul == std::string_view::npos) {
      ptn::fuzz::check_mesh(ptn::data::parse_obj(input, "fuzz.obj"));
    } else {
      const std::string_view mtl = input.substr(nul + 1);
      std::ofstream(mtl_dir() / "m.mtl", std::ios::binary | std::ios::trunc)
          .write(mtl.data(), static_cast<std::streamsize>(mtl.size()));
      ptn::fuzz::check_mesh(ptn::data::detail::parse_obj_text(input.substr(0, nul), "fuzz.obj", &mtl_dir()));
    }
  } catch (const ptn::data::DataError&) {
  }
  return 0;
}
