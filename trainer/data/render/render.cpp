#include "trainer/data/render/render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/render/raster.h"
#include "trainer/data/render/srgb.h"

namespace ptn::data {
namespace {

constexpr std::uint32_t kMaxSamples = 4096;  // samples per side: bounds the buffers at 16M samples

void check_options(const RenderOptions& o) {
  if (o.supersample < 1 || o.supersample > 16)
    throw DataError("render: supersample " + std::to_string(o.supersample) + " is not in 1 .. 16");
  for (const auto size : {o.image_size, o.mask_size}) {
    if (size == 0) continue;
    if (size < 2 || std::uint64_t{size} * o.supersample > kMaxSamples)
      throw DataError("render: image size " + std::to_string(size) + " with supersample " +
                      std::to_string(o.supersample) + " is out of range (2 .. " + std::to_string(kMaxSamples) +
                      " samples per side)");
  }
  if (!std::isfinite(o.ambient) || !std::isfinite(o.diffuse) || !o.light_direction.allFinite() ||
      !o.default_color.allFinite())
    throw DataError("render: lighting options are not finite");
}

void check_camera(const nn::Camera& c, const nn::View& v) {
  if (!(c.focal > 0) || !(c.near > 0) || !std::isfinite(c.focal) || !std::isfinite(c.distance) ||
      !std::isfinite(c.near) || !std::isfinite(v.azimuth) || !std::isfinite(v.elevation))
    throw DataError("render: camera needs a positive focal length and near plane and finite values");
}

void check_mesh(const Mesh& mesh) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite()) throw DataError("render: mesh vertex " + std::to_string(i) + " is not finite");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const auto index : mesh.triangles[t])
      if (index >= mesh.vertices.size())
        throw DataError("render: mesh triangle " + std::to_string(t) + " uses vertex " + std::to_string(index) +
                        " of " + std::to_string(mesh.vertices.size()));
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.triangles.size())
    throw DataError("render: mesh has " + std::to_string(mesh.colors.size()) + " colours for " +
                    std::to_string(mesh.triangles.size()) + " triangles");
}

float clamp01(float v) { return v > 0.0f ? std::min(v, 1.0f) : 0.0f; }  // NaN -> 0

// Flat, two-sided shading of every face in linear light.
std::vector<Eigen::Vector3f> shade_faces(const Mesh& mesh, const Eigen::Matrix4d& to_camera, const Eigen::Vector3d& eye,
                                         const RenderOptions& o) {
  // Rows of the camera matrix are e, f g, f r (docs/camera.md): the camera's axes.
  const Eigen::Vector3d forward = to_camera.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3d down = to_camera.block<1, 3>(1, 0).transpose().normalized();
  const Eigen::Vector3d right = to_camera.block<1, 3>(2, 0).transpose().normalized();
  Eigen::Vector3d light =
      o.light_direction.x() * right + o.light_direction.y() * down + o.light_direction.z() * forward;
  if (light.norm() > 0) light.normalize();

  std::vector<Eigen::Vector3f> shades(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    // Sorted indices: the normal is computed alike whatever the winding.
    auto idx = mesh.triangles[t];
    std::sort(idx.begin(), idx.end());
    const Eigen::Vector3d a = mesh.vertices[idx[0]].cast<double>();
    Eigen::Vector3d n = (mesh.vertices[idx[1]].cast<double>() - a).cross(mesh.vertices[idx[2]].cast<double>() - a);
    double lambert = 0;
    if (n.norm() > 0) {
      n.normalize();
      if (n.dot(eye - a) < 0) n = -n;  // two-sided: the side facing the camera
      lambert = std::max(0.0, n.dot(light));
    }
    const Eigen::Vector3f albedo = mesh.colors.empty() ? o.default_color : mesh.colors[t];
    const float light_level = o.ambient + o.diffuse * static_cast<float>(lambert);
    for (int c = 0; c < 3; ++c) shades[t][c] = clamp01(clamp01(albedo[c]) * light_level);
  }
  return shades;
}

// Sample buffers, kept per thread between calls: allocating (and page-faulting) them for
// every view cost about a third of the time. Results never depend on what was there.
struct Scratch {
  std::vector<float> depth;
  std::vector<std::uint32_t> face;
  std::vector<std::uint8_t> covered;
};
constexpr std::size_t kKeepSamples = std::size_t{1} << 20;  // larger buffers are not kept

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

template <class T>
void reset(std::vector<T>& v, std::size_t n, T value) {
  if (v.capacity() > kKeepSamples && n <= kKeepSamples) std::vector<T>().swap(v);
  v.assign(n, value);
}

Image resolve_rgb(const std::vector<raster::ScreenTriangle>& triangles, const std::vector<Eigen::Vector3f>& shades,
                  std::uint32_t size, std::uint32_t supersample) {
  const raster::SampleGrid grid{size, supersample};
  const std::size_t side = grid.side();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  auto& depth = scratch().depth;  // 1/z: larger is nearer, 0 is infinitely far
  auto& face = scratch().face;
  reset(depth, side * side, 0.0f);
  reset(face, side * side, kNone);
  for (const auto& t : triangles) {
    raster::rasterize(t, grid, [&](std::size_t i, double inv_z) {
      const auto w = static_cast<float>(inv_z);
      if (w > depth[i]) {
        depth[i] = w;
        face[i] = t.face;
      }
    });
  }
  Image image(size, size, 3);
  const float scale = 1.0f / static_cast<float>(supersample * supersample);
  for (std::uint32_t r = 0; r < size; ++r) {
    for (std::uint32_t c = 0; c < size; ++c) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t a = 0; a < supersample; ++a) {
        const std::size_t row = (std::size_t{r} * supersample + a) * side + std::size_t{c} * supersample;
        for (std::uint32_t b = 0; b < supersample; ++b) {
          const std::uint32_t f = face[row + b];
          sum += f == kNone ? Eigen::Vector3f::Ones() : shades[f];  // white background
        }
      }
      std::uint8_t* out = image.at(r, c);
      for (int k = 0; k < 3; ++k) out[k] = linear_to_srgb8(sum[k] * scale);
    }
  }
  return image;
}

Image resolve_mask(const std::vector<raster::ScreenTriangle>& triangles, std::uint32_t size,
                   std::uint32_t supersample) {
  const raster::SampleGrid grid{size, supersample};
  const std::size_t side = grid.side();
  auto& covered = scratch().covered;
  reset(covered, side * side, std::uint8_t{0});
  for (const auto& t : triangles) raster::rasterize(t, grid, [&](std::size_t i, double) { covered[i] = 1; });
  Image mask(size, size, 1);
  const std::uint32_t count = supersample * supersample;
  for (std::uint32_t r = 0; r < size; ++r) {
    for (std::uint32_t c = 0; c < size; ++c) {
      std::uint32_t n = 0;
      for (std::uint32_t a = 0; a < supersample; ++a) {
        const std::size_t row = (std::size_t{r} * supersample + a) * side + std::size_t{c} * supersample;
        for (std::uint32_t b = 0; b < supersample; ++b) n += covered[row + b];
      }
      *mask.at(r, c) = static_cast<std::uint8_t>((n * 255 * 2 + count) / (2 * count));  // rounded
    }
  }
  return mask;
}

}  // namespace

RenderedView render_view(const Mesh& mesh, const nn::Camera& camera, const nn::View& view,
                         const RenderOptions& options) {
  check_options(options);
  check_camera(camera, view);
  check_mesh(mesh);

  const Eigen::Matrix4d to_camera = nn::camera_matrix(camera, view);
  std::vector<raster::CameraPoint> points(mesh.vertices.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = mesh.vertices[i];
    const Eigen::Vector4d s = to_camera * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    points[i] = {s[2], s[1], s[0]};
  }
  std::vector<raster::ScreenTriangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    raster::clip_triangle({points[tri[0]], points[tri[1]], points[tri[2]]}, camera.near, static_cast<std::uint32_t>(t),
                          triangles);
  }

  RenderedView out;
  if (options.image_size > 0) {
    const auto shades = shade_faces(mesh, to_camera, nn::camera_position(camera, view), options);
    out.rgb = resolve_rgb(triangles, shades, options.image_size, options.supersample);
  }
  if (options.mask_size > 0) out.mask = resolve_mask(triangles, options.mask_size, options.supersample);
  return out;
}

}  // namespace ptn::data
