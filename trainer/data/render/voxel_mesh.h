// Voxels as geometry: the exposed faces of a volume as a mesh, and a rendered preview.
#pragma once

#include <cstdint>

#include "nn/camera.h"
#include "trainer/data/image.h"
#include "trainer/data/mesh.h"
#include "trainer/data/volume.h"

namespace ptn::data {

// Two triangles per voxel face not shared with another occupied voxel, wound outwards;
// voxel (d, h, w) is the cube of side 2 / (N - 1) around p = 2 (d, h, w) / (N - 1) - 1.
// Corners are shared, so a connected set of voxels gives a closed mesh.
Mesh voxel_surface_mesh(const Volume& volume);

// The voxel surface rendered through the camera: size x size RGB on white.
Image render_volume(const Volume& volume, const nn::Camera& camera, const nn::View& view, std::uint32_t size);

}  // namespace ptn::data
