// Mesh to occupancy volume, in the volume frame of docs/camera.md ("Mesh to volume").
//
// Voxel (d, h, w) of an N^3 volume is the cube of side 2/(N-1) centred at
// p = 2 i / (N - 1) - 1 per axis (align corners), so the outer voxel centres lie on
// the faces of [-1, 1]^3 and the grid's cubes reach half a voxel beyond them; a mesh
// normalised into [-1, 1]^3 is covered entirely.
//
// Surface: every voxel whose closed cube a triangle touches (exact separating-axis
// test, triangle_box.h). A triangle lying exactly on the face between two voxel
// layers marks both. The surface is thus conservative: thin parts (chair legs, sheet
// walls) never vanish, and objects grow by up to half a voxel diagonal on each side.
//
// Interior: real meshes are not watertight, self-intersect, repeat faces and flip
// normals, so no parity or winding is used. A voxel that is not surface is inside
// when the surface blocks it in at least 5 of the 6 axis directions: looking along
// +d, -d, +h, -h, +w, -w from its centre, the line of voxels meets a surface voxel
// before leaving the grid. One open side is forgiven (an open box or a box missing
// its bottom fills like a closed one), two are not: the space under a table, between
// the arms of a sofa or in the hole of a torus stays empty. Orientation plays no part,
// so flipped normals change nothing, and overlapping parts give their union. Open
// containers (a cup, a drawer) fill up, as a closed box would. Cost: O(N^3) with six
// prefix scans, after O(voxels in each triangle's bounding box) for the surface.
//
// Resolution: voxelize() applies surface and interior at 4x the resolution, then takes
// a voxel as occupied when at least a quarter of its 64 fine voxels are. The half-voxel
// growth of the conservative surface shrinks to an eighth, so the voxels' silhouettes match
// rendered masks (mean IoU 0.91 over the procedural families, against 0.87 at 1x,
// tests/nn/dataset_camera_test.cpp). Parts thinner than about half a voxel may vanish;
// in a mask at the projector's resolution they would cover under a quarter pixel.
#pragma once

#include <cstdint>

#include "trainer/data/mesh.h"
#include "trainer/data/volume.h"

namespace ptn::data {

struct VoxelizeOptions {
  std::uint32_t supersample = 4;  // fine voxels per voxel and axis (1: the rule above at N)
  float min_fraction = 0.25f;     // share of its fine voxels a voxel needs to be occupied
};

// The voxelisation above: surface plus interior, at supersample x the resolution, then
// each voxel occupied when at least min_fraction of its fine voxels are. DataError for a
// resolution outside [2, 1024], an index out of range or a non-finite vertex. Parts
// outside the grid are clipped.
Volume voxelize(const Mesh& mesh, std::uint32_t resolution, const VoxelizeOptions& options = {});

// Surface plus interior at `resolution` itself (voxelize with supersample 1).
Volume voxelize_solid(const Mesh& mesh, std::uint32_t resolution);

// Only the surface voxels (the first half of voxelize).
Volume voxelize_surface(const Mesh& mesh, std::uint32_t resolution);

// Adds the interior of a surface voxelisation by the 5-of-6 blocked directions rule.
void fill_interior(Volume& surface);

}  // namespace ptn::data
