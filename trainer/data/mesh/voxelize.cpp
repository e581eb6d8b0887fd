#include "trainer/data/mesh/voxelize.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/mesh/triangle_box.h"

namespace ptn::data {

Volume voxelize_surface(const Mesh& mesh, std::uint32_t resolution) {
  if (resolution < 2 || resolution > 1024)
    throw DataError("voxelize: resolution " + std::to_string(resolution) + " outside [2, 1024]");
  const std::uint32_t n = resolution;
  // Voxel coordinates: voxel i is the cube [i - 1/2, i + 1/2] per axis.
  const double to_voxel = 0.5 * (n - 1);
  std::vector<Eigen::Vector3d> points(mesh.vertices.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = (mesh.vertices[i].cast<double>().array() + 1.0) * to_voxel;
    if (!points[i].allFinite()) throw DataError("voxelize: vertex " + std::to_string(i) + " is not finite");
  }
  Volume volume(n);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
  for (const auto& t : mesh.triangles) {
    if (t[0] >= points.size() || t[1] >= points.size() || t[2] >= points.size())
      throw DataError("voxelize: triangle index out of range");
    const Eigen::Vector3d &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    // Voxels whose cube meets the bounding box, clipped to the grid.
    std::int64_t first[3], last[3];
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      const double f = std::max(0.0, std::ceil(lo[k] - 0.5));
      const double l = std::min(static_cast<double>(n - 1), std::floor(hi[k] + 0.5));
      outside = outside || f > l;
      first[k] = static_cast<std::int64_t>(f);
      last[k] = static_cast<std::int64_t>(l);
    }
    if (outside) continue;
    for (std::int64_t d = first[0]; d <= last[0]; ++d) {
      for (std::int64_t h = first[1]; h <= last[1]; ++h) {
        for (std::int64_t w = first[2]; w <= last[2]; ++w) {
          auto& voxel =
              volume.at(static_cast<std::uint32_t>(d), static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(w));
          if (voxel) continue;
          const Eigen::Vector3d centre(static_cast<double>(d), static_cast<double>(h), static_cast<double>(w));
          if (triangle_box_overlap(a, b, c, centre, half)) voxel = 1;
        }
      }
    }
  }
  return volume;
}

void fill_interior(Volume& surface) {
  const std::size_t n = surface.size;
  if (n == 0) return;
  // blocked[v]: in how many of the 6 axis directions a surface voxel lies beyond v.
  std::vector<std::uint8_t> blocked(n * n * n, 0);
  const std::size_t strides[3] = {n * n, n, 1};
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t step = strides[axis];
    const std::size_t other1 = strides[(axis + 1) % 3], other2 = strides[(axis + 2) % 3];
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t base = i * other1 + j * other2;
        bool seen = false;  // a surface voxel behind, scanning forwards
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t v = base + k * step;
          if (surface.voxels[v])
            seen = true;
          else if (seen)
            ++blocked[v];
        }
        seen = false;  // and scanning backwards
        for (std::size_t k = n; k-- > 0;) {
          const std::size_t v = base + k * step;
          if (surface.voxels[v])
            seen = true;
          else if (seen)
            ++blocked[v];
        }
      }
    }
  }
  for (std::size_t v = 0; v < blocked.size(); ++v) {
    if (blocked[v] >= 5) surface.voxels[v] = 1;
  }
}

Volume voxelize_solid(const Mesh& mesh, std::uint32_t resolution) {
  Volume volume = voxelize_surface(mesh, resolution);
  fill_interior(volume);
  return volume;
}

Volume voxelize(const Mesh& mesh, std::uint32_t resolution, const VoxelizeOptions& options) {
  const std::uint32_t n = resolution, s = options.supersample;
  if (s < 1 || s > 8) throw DataError("voxelize: supersample " + std::to_string(s) + " outside [1, 8]");
  if (s == 1) return voxelize_solid(mesh, n);
  if (resolution < 2 || resolution > 1024)
    throw DataError("voxelize: resolution " + std::to_string(resolution) + " outside [2, 1024]");
  // The fine grid of m = s n voxels tiles the same cubes: coarse voxel coordinate u
  // (cube i = [i - 1/2, i + 1/2]) is fine coordinate (u + 1/2) s - 1/2. Map the mesh so
  // that the fine grid is an align-corners grid of its own.
  const std::uint32_t m = s * n;
  const double coarse = 0.5 * (n - 1), fine = 0.5 * (m - 1);
  Mesh scaled = mesh;
  for (auto& v : scaled.vertices) {
    const Eigen::Array3d u = (v.cast<double>().array() + 1.0) * coarse;
    v = (((u + 0.5) * s - 0.5) / fine - 1.0).cast<float>();
  }
  const Volume solid = voxelize_solid(scaled, m);
  // Coarse voxel = its s^3 fine voxels; occupied when at least min_fraction of them are.
  Volume volume(n);
  const auto need = static_cast<std::uint32_t>(std::ceil(options.min_fraction * s * s * s - 1e-9));
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w) {
        std::uint32_t count = 0;
        for (std::uint32_t a = 0; a < s; ++a)
          for (std::uint32_t b = 0; b < s; ++b)
            for (std::uint32_t c = 0; c < s; ++c) count += solid.at(d * s + a, h * s + b, w * s + c);
        volume.at(d, h, w) = count >= std::max(1u, need);
      }
  return volume;
}

}  // namespace ptn::data
