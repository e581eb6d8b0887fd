#include "trainer/data/render/voxel_mesh.h"

#include <array>
#include <string>
#include <unordered_map>

#include "trainer/data/error.h"
#include "trainer/data/render/render.h"

namespace ptn::data {
namespace {

void check_volume(const Volume& v) {
  if (v.size < 2 || v.size > 1024)
    throw DataError("voxel mesh: volume size " + std::to_string(v.size) + " is not in 2 .. 1024");
  if (v.voxels.size() != std::size_t{v.size} * v.size * v.size)
    throw DataError("voxel mesh: volume of size " + std::to_string(v.size) + " holds " +
                    std::to_string(v.voxels.size()) + " voxels");
}

}  // namespace

Mesh voxel_surface_mesh(const Volume& volume) {
  check_volume(volume);
  const std::uint32_t n = volume.size;
  const float step = 2.0f / static_cast<float>(n - 1);
  Mesh mesh;
  // Corner (a, b, c) of the (N+1)^3 lattice lies half a voxel below voxel (a, b, c).
  // The map only finds shared corners; vertex order follows the voxel scan, so it is deterministic.
  std::unordered_map<std::uint64_t, std::uint32_t> corner_index;
  auto corner = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const std::uint64_t key = (std::uint64_t{a} * (n + 1) + b) * (n + 1) + c;
    const auto [it, added] = corner_index.try_emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (added)
      mesh.vertices.emplace_back((static_cast<float>(a) - 0.5f) * step - 1.0f,
                                 (static_cast<float>(b) - 0.5f) * step - 1.0f,
                                 (static_cast<float>(c) - 0.5f) * step - 1.0f);
    return it->second;
  };
  auto occupied = [&](std::int64_t d, std::int64_t h, std::int64_t w) {
    if (d < 0 || h < 0 || w < 0 || d >= n || h >= n || w >= n) return false;
    return volume.at(static_cast<std::uint32_t>(d), static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(w)) != 0;
  };
  for (std::uint32_t d = 0; d < n; ++d) {
    for (std::uint32_t h = 0; h < n; ++h) {
      for (std::uint32_t w = 0; w < n; ++w) {
        if (volume.at(d, h, w) == 0) continue;
        const std::array<std::uint32_t, 3> voxel{d, h, w};
        for (int axis = 0; axis < 3; ++axis) {
          for (int sign : {-1, 1}) {
            std::array<std::int64_t, 3> next{d, h, w};
            next[axis] += sign;
            if (occupied(next[0], next[1], next[2])) continue;
            // The face's plane is lattice coordinate voxel[axis] (+1 on the + side); the
            // other two axes (u, v) follow cyclically, so u x v = +axis.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::array<std::uint32_t, 4> quad{};
            const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
            for (int k = 0; k < 4; ++k) {
              std::array<std::uint32_t, 3> c = voxel;
              c[axis] += sign > 0 ? 1 : 0;
              c[u] += du[k];
              c[v] += dv[k];
              quad[k] = corner(c[0], c[1], c[2]);
            }
            if (sign > 0) {
              mesh.triangles.push_back({quad[0], quad[1], quad[2]});
              mesh.triangles.push_back({quad[0], quad[2], quad[3]});
            } else {
              mesh.triangles.push_back({quad[0], quad[2], quad[1]});
              mesh.triangles.push_back({quad[0], quad[3], quad[2]});
            }
          }
        }
      }
    }
  }
  return mesh;
}

Image render_volume(const Volume& volume, const nn::Camera& camera, const nn::View& view, std::uint32_t size) {
  RenderOptions options;
  options.image_size = size;
  options.mask_size = 0;
  return render_view(voxel_surface_mesh(volume), camera, view, options).rgb;
}

}  // namespace ptn::data
