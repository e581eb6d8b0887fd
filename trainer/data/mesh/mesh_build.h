// Internal to the mesh parsers: turning polygons into triangles and the final checks.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/mesh.h"

namespace ptn::data::detail {

// Appends the fan (i0, ik, ik+1) of a polygon with checked indices; triangles that
// repeat an index are dropped (they have no area and upset normals downstream).
inline void add_fan(Mesh& mesh, const std::uint32_t* index, std::size_t count) {
  for (std::size_t k = 1; k + 1 < count; ++k) {
    const std::uint32_t a = index[0], b = index[k], c = index[k + 1];
    if (a == b || b == c || a == c) continue;
    mesh.triangles.push_back({a, b, c});
  }
}

// Throws unless the parsed mesh has a triangle and only finite vertices.
inline void check_parsed(const Mesh& mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw DataError(name + ": no faces (or only degenerate ones)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) throw DataError(name + ": vertex " + std::to_string(i + 1) + " is not finite");
  }
}

}  // namespace ptn::data::detail
