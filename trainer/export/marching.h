// The iso surface of a predicted volume as a triangle mesh, for OBJ export and renders.
#pragma once

#include <cstdint>
#include <span>

#include "trainer/data/mesh.h"

namespace ptn::out {

// The surface {v = iso} of N^3 values (index (d * N + h) * N + w) in the volume frame of
// docs/camera.md: voxel centre i at p = 2 i / (N - 1) - 1. Marching tetrahedra: each cube of
// 8 voxel centres is cut into the 6 tetrahedra of the Kuhn split (all around the d+h+w
// diagonal, so neighbouring cubes cut their shared faces alike), and each tetrahedron gets
// the exact level set of the linear interpolant of its 4 values. The volume is padded with
// zeros, so the mesh is closed; voxels with v > iso (NaN counts as 0) are inside, triangles
// are wound counterclockwise seen from outside, and vertices are shared along edges, so
// every edge is used by exactly two triangles in opposite directions. A value exactly equal
// to iso can give zero-area triangles (the topology stays closed). Deterministic.
// ExportError unless values.size() == N^3, 2 <= N <= 1024 and 0 < iso (finite).
data::Mesh marching_cubes(std::span<const float> values, std::uint32_t n, float iso = 0.5f);

}  // namespace ptn::out
