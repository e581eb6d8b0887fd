// A triangle mesh, the common currency of the data pipeline: loaders and the
// procedural families make them, the voxeliser and the renderer consume them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace ptn::data {

struct Mesh {
  // Positions in the volume frame of docs/camera.md once normalised: (p0, p1, p2), p1 up.
  std::vector<Eigen::Vector3f> vertices;
  // Vertex indices; winding is not trusted (real meshes have flipped faces).
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // Linear RGB in [0, 1] per triangle, or empty for the renderer's default colour.
  std::vector<Eigen::Vector3f> colors;

  bool empty() const { return triangles.empty(); }
  // Appends `other` (its indices shifted); colours are kept only if both sides have them.
  void append(const Mesh& other);
};

inline void Mesh::append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  const bool keep_colors = colors.size() == triangles.size() && other.colors.size() == other.triangles.size();
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  if (keep_colors) {
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  } else {
    colors.clear();
  }
}

}  // namespace ptn::data
