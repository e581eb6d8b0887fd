// Internal to the mesh loaders: the OBJ parser with optional materials.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "trainer/data/mesh.h"

namespace ptn::data::detail {

// Parses OBJ text. With mtl_dir, the .mtl files named by `mtllib` are read from that
// folder and each face takes its material's Kd as colour; any trouble with them
// (missing, unreadable, a bad Kd, a face without material) leaves the mesh uncoloured.
Mesh parse_obj_text(std::string_view text, const std::string& name, const std::filesystem::path* mtl_dir);

}  // namespace ptn::data::detail
