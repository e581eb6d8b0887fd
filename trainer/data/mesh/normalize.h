// Bringing a mesh into the volume frame of docs/camera.md: p1 up, the object's front
// facing -p0 (towards the camera of azimuth 0), inside [-1, 1]^3.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "trainer/data/mesh.h"

namespace ptn::data {

// The rotation (det +1) taking a source frame whose up and front axes are given as
// "+x", "-y", "z" (sign optional, case-insensitive) to the volume frame: up -> +p1,
// front -> -p0. ShapeNetCore v2 ("+y", "-z") gives (p0, p1, p2) = (Z, Y, -X).
// DataError for an unknown axis or a parallel pair.
Eigen::Matrix3f axes_to_volume(std::string_view up, std::string_view front);

// Applies a linear map to every vertex.
void transform_mesh(Mesh& mesh, const Eigen::Matrix3f& m);

// Centres the bounding box of the vertices the triangles use at the origin and scales
// uniformly so that its longest side spans [-(1 - margin), 1 - margin]; unused
// vertices move along but do not count. DataError for no faces, zero extent, a
// non-finite vertex or a margin outside [0, 1).
void normalize_mesh(Mesh& mesh, float margin = 0.05f);

}  // namespace ptn::data
