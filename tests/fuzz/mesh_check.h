// Shared by the mesh fuzz targets: what every mesh a parser returns must satisfy.
#pragma once

#include "fuzz_check.h"
#include "trainer/data/mesh.h"

namespace ptn::fuzz {

// At least one triangle, indices in range and distinct, finite vertices, one colour in
// [0, 1] per triangle or none (mesh_io.h).
inline void check_mesh(const data::Mesh& mesh) {
  PTN_FUZZ_CHECK(!mesh.triangles.empty());
  for (const auto& t : mesh.triangles) {
    for (const auto v : t) PTN_FUZZ_CHECK(v < mesh.vertices.size());
    PTN_FUZZ_CHECK(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
  for (const auto& v : mesh.vertices) PTN_FUZZ_CHECK(v.allFinite());
  PTN_FUZZ_CHECK(mesh.colors.empty() || mesh.colors.size() == mesh.triangles.size());
  for (const auto& c : mesh.colors) PTN_FUZZ_CHECK(c.minCoeff() >= 0.0f && c.maxCoeff() <= 1.0f);
}

}  // namespace ptn::fuzz
