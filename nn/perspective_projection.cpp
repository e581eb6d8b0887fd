#include "nn/perspective_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/perspective_projection_backward.h"
#include "shaders/perspective_projection_forward.h"

namespace ptn::nn {
namespace {

using RowMajor4d = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

void check_grid(const std::string& op, const SamplingGrid& grid) {
  if (grid.depth < 2 || grid.height < 2 || grid.width < 2)
    throw rt::Error(op + ": sampling grid " + to_string({grid.depth, grid.height, grid.width}) +
                    " needs at least 2 samples along each axis");
  if (!(grid.near > 0 && grid.far > grid.near))
    throw rt::Error(op + ": depth range [" + std::to_string(grid.near) + ", " + std::to_string(grid.far) +
                    "] needs 0 < near < far");
}

void check_volume_shape(const std::string& op, const char* arg, const Shape& s) {
  if (s.size() != 5 || s[1] != 1 || s[2] < 2 || s[3] < 2 || s[4] < 2)
    throw rt::Error(op + ": " + arg + " has shape " + to_string(s) + ", expected [B, 1, D, H, W] with D, H, W >= 2");
}

void check_indexable(const std::string& op, const char* arg, std::uint64_t count) {
  if (count > std::numeric_limits<std::uint32_t>::max())
    throw rt::Error(op + ": " + arg + " has " + std::to_string(count) + " elements, more than 32-bit indices reach");
}

// The shaders' geometry; Shape [B, 1, D, H, W] gives the volume, `views` is K.
shader::PerspectiveGrid push_grid(const Shape& volume, std::uint32_t views, const SamplingGrid& grid) {
  const auto disparity_far = static_cast<float>(1.0 / grid.far);
  const auto disparity_step = static_cast<float>((1.0 / grid.near - 1.0 / grid.far) / (grid.depth - 1.0));
  return {views, volume[2], volume[3], volume[4], grid.depth, grid.height, grid.width, disparity_far, disparity_step};
}

// The checks the forward and the backward share; returns K.
std::uint32_t check_projection(const std::string& op, const Shape& volume, const TensorView& cameras,
                               const SamplingGrid& grid, const TensorView& images, const char* images_arg,
                               rt::BufferView argmax) {
  check_grid(op, grid);
  if (cameras.shape.size() != 4 || cameras.shape[0] < 1 || cameras.shape[1] < 1)
    throw rt::Error(op + ": cameras has shape " + to_string(cameras.shape) + ", expected [B, K, 4, 4]");
  const std::uint32_t b = volume[0], k = cameras.shape[1];
  check_shape(op.c_str(), "cameras", cameras, {b, k, 4, 4});
  check_shape(op.c_str(), images_arg, images, {b, k, grid.height, grid.width});
  check_indexable(op, images_arg, images.numel());
  check_indexable(op, "volume", numel(volume));
  if (argmax.size < 4 * images.numel())
    throw rt::Error(op + ": argmax holds " + std::to_string(argmax.size / 4) + " uint32 values, " +
                    std::to_string(images.numel()) + " needed");
  return k;
}

Eigen::Vector3d sample_voxel(const std::vector<double>& cameras, std::uint32_t image, const SamplingGrid& grid,
                             const Shape& vs, std::uint32_t k, std::uint32_t i, std::uint32_t j) {
  const Eigen::Map<const RowMajor4d> m(cameras.data() + 16 * std::size_t(image));
  const Eigen::Vector4d p = m * grid.point(k, i, j);
  return {align_corners_to_index(p[0], vs[2]), align_corners_to_index(p[1], vs[3]),
          align_corners_to_index(p[2], vs[4])};
}

// Calls f(offset within the object's volume, weight) for each trilinear corner of v inside the volume.
template <class F>
void for_each_corner(const Eigen::Vector3d& v, const Shape& vs, F f) {
  const std::int64_t n[3] = {vs[2], vs[3], vs[4]};
  for (int a = 0; a < 3; ++a)
    if (!(v[a] > -1.0 && v[a] < double(n[a]))) return;  // outside the support (also NaN)
  std::int64_t c0[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<std::int64_t>(std::floor(v[a]));
    frac[a] = v[a] - double(c0[a]);
  }
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1.0;
    std::int64_t offset = 0;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const int up = (corner >> (2 - a)) & 1;
      const std::int64_t c = c0[a] + up;
      inside = inside && c >= 0 && c < n[a];
      w *= up ? frac[a] : 1.0 - frac[a];
      offset = offset * n[a] + c;
    }
    if (inside) f(offset, w);
  }
}

// Workgroups of a power of two (at most 64) invocations, each a tile of pixels
// (perspective_pixel in the shaders).
rt::KernelSpec tile_spec(const rt::Context& context) {
  std::uint32_t wg = 1;
  while (wg * 2 <= std::min<std::uint32_t>(64, context.limits().max_workgroup_invocations)) wg *= 2;
  rt::KernelSpec spec;
  spec.workgroup = {wg, 1, 1};
  return spec;
}

// Tiles covering an image: 2^ceil(m/2) x 2^floor(m/2) pixels for 2^m invocations.
std::uint32_t tiles(const rt::Kernel& k, const SamplingGrid& grid) {
  std::uint32_t m = 0;
  while ((2u << m) <= k.workgroup()[0]) ++m;
  const std::uint32_t w = 1u << ((m + 1) / 2), h = 1u << (m / 2);
  return ((grid.width + w - 1) / w) * ((grid.height + h - 1) / h);
}

}  // namespace

std::vector<float> projection_cameras(const Camera& camera, std::span<const View> views, std::uint32_t objects) {
  std::vector<float> out;
  out.reserve(std::size_t(objects) * views.size() * 16);
  for (std::uint32_t b = 0; b < objects; ++b)
    for (const View& view : views) {
      const RowMajor4d m = inverse_camera_matrix(camera, view);
      for (int e = 0; e < 16; ++e) out.push_back(static_cast<float>(m.data()[e]));
    }
  return out;
}

// Six words of sums per voxel, then one flag word.
std::uint64_t perspective_projection_backward_scratch_bytes(const Shape& volume) { return numel(volume) * 24 + 4; }

void perspective_projection_forward(rt::Graph& graph, const TensorView& volume, const TensorView& cameras,
                                    const SamplingGrid& grid, const TensorView& silhouettes, rt::BufferView argmax) {
  const std::string op = "perspective_projection_forward";
  check_volume_shape(op, "volume", volume.shape);
  check_shape(op.c_str(), "volume", volume, volume.shape);
  const std::uint32_t views = check_projection(op, volume.shape, cameras, grid, silhouettes, "silhouettes", argmax);
  const std::uint32_t images = volume.shape[0] * views, pixels = grid.height * grid.width;
  rt::Context& context = graph.context();
  // Its r32f build fetches 8 texels a sample; on Mesa 25's lavapipe, where each fetch is a
  // call, the storage build runs 1.25-1.43x faster (docs/benchmarks.md); the same bits.
  const bool texel = cpu_reads_texels(context, volume.view) && !mesa25_lavapipe(context);
  const rt::Kernel& k =
      context.kernel(texel ? shaders::perspective_projection_forward_texel : shaders::perspective_projection_forward,
                     tile_spec(context));
  // Work as if every sample were visited: 8 multiply-adds and the position per sample;
  // bytes: the volume once, cameras, silhouettes and argmax.
  const double samples = double(images) * pixels * grid.depth;
  const rt::Work work{samples * 22.0, 4.0 * volume.numel() + 64.0 * images + 8.0 * images * pixels};
  graph.dispatch(k, {tiles(k, grid), images, 1},
                 {rt::in(volume.view), rt::in(cameras.view), rt::out(silhouettes.view),
                  rt::out(rt::BufferView{argmax.buffer, argmax.offset, silhouettes.bytes()})},
                 shader::PerspectiveProjectionForwardPush{push_grid(volume.shape, views, grid)}, work, op);
}

void perspective_projection_backward(rt::Graph& graph, const TensorView& grad_silhouettes, rt::BufferView argmax,
                                     const TensorView& cameras, const SamplingGrid& grid, rt::BufferView scratch,
                                     const TensorView& grad_volume, bool accumulate) {
  const std::string op = "perspective_projection_backward";
  check_volume_shape(op, "grad_volume", grad_volume.shape);
  check_shape(op.c_str(), "grad_volume", grad_volume, grad_volume.shape);
  const std::uint32_t views =
      check_projection(op, grad_volume.shape, cameras, grid, grad_silhouettes, "grad_silhouettes", argmax);
  const std::uint64_t sums_bytes = perspective_projection_backward_scratch_bytes(grad_volume.shape);
  check_indexable(op, "the scratch", sums_bytes / 4);
  if (scratch.size < sums_bytes)
    throw rt::Error(op + ": scratch of " + std::to_string(scratch.size) + " bytes, " + std::to_string(sums_bytes) +
                    " needed");
  const rt::BufferView sums{scratch.buffer, scratch.offset, sums_bytes};
  const std::uint32_t objects = grad_volume.shape[0], images = objects * views;
  rt::Context& context = graph.context();
  const rt::Kernel& scatter = context.kernel(shaders::perspective_projection_backward, tile_spec(context));
  const shader::PerspectiveProjectionBackwardPush push{push_grid(grad_volume.shape, views, grid), objects};
  const double pixels = double(grad_silhouettes.numel());
  graph.fill(sums, 0, op + " (zero sums)");
  // Per pixel: gradient and argmax in, 8 corners of about 2 atomics.
  graph.dispatch(
      scatter, {tiles(scatter, grid), images, 1},
      {rt::in(grad_silhouettes.view), rt::in(rt::BufferView{argmax.buffer, argmax.offset, grad_silhouettes.bytes()}),
       rt::in(cameras.view), rt::inout(sums)},
      push, {pixels * 8 * 4, pixels * 8 + 64.0 * images + pixels * 8 * 8}, op + " (scatter)");
  // Per voxel: 6 words in, 1 float out (and 1 in).
  const std::uint32_t count = static_cast<std::uint32_t>(grad_volume.numel());
  const rt::BufferView voxel_sums{sums.buffer, sums.offset, sums.size - 4};
  stream(
      graph, shaders::perspective_projection_backward_resolve, shaders::perspective_projection_backward_resolve_cpu,
      elementwise_spec(context), count,
      {{rt::in(voxel_sums), true, 6}, {rt::in(sums), false}, {rt::in(grad_volume.view)}, {rt::out(grad_volume.view)}},
      shader::PerspectiveProjectionResolvePush{0, accumulate ? 1u : 0u, 6 * count},
      {8, 24.0 + 4 * (accumulate ? 2 : 1)}, op + " (resolve)");
}

ProjectionReference perspective_projection_forward_reference(const std::vector<double>& volume,
                                                             const Shape& volume_shape,
                                                             const std::vector<double>& cameras, std::uint32_t views,
                                                             const SamplingGrid& grid) {
  const std::uint32_t images = volume_shape[0] * views, pixels = grid.height * grid.width;
  ProjectionReference r{std::vector<double>(std::size_t(images) * pixels),
                        std::vector<std::uint32_t>(std::size_t(images) * pixels)};
  for (std::uint32_t image = 0; image < images; ++image)
    for (std::uint32_t i = 0; i < grid.height; ++i)
      for (std::uint32_t j = 0; j < grid.width; ++j) {
        double best = -std::numeric_limits<double>::infinity();
        std::uint32_t best_k = 0;
        for (std::uint32_t k = 0; k < grid.depth; ++k) {
          const double v =
              perspective_projection_sample_reference(volume, volume_shape, cameras, views, grid, image, k, i, j);
          if (v > best) {
            best = v;
            best_k = k;
          }
        }
        r.silhouettes[std::size_t(image) * pixels + i * grid.width + j] = best;
        r.argmax[std::size_t(image) * pixels + i * grid.width + j] = best_k;
      }
  return r;
}

double perspective_projection_sample_reference(const std::vector<double>& volume, const Shape& volume_shape,
                                               const std::vector<double>& cameras, std::uint32_t views,
                                               const SamplingGrid& grid, std::uint32_t image, std::uint32_t k,
                                               std::uint32_t i, std::uint32_t j) {
  const std::size_t base = std::size_t(image / views) * volume_shape[2] * volume_shape[3] * volume_shape[4];
  double value = 0.0;
  for_each_corner(sample_voxel(cameras, image, grid, volume_shape, k, i, j), volume_shape,
                  [&](std::int64_t offset, double w) { value += w * volume[base + offset]; });
  return value;
}

std::vector<double> perspective_projection_backward_reference(const std::vector<double>& grad_silhouettes,
                                                              const std::vector<std::uint32_t>& argmax,
                                                              const std::vector<double>& cameras, std::uint32_t views,
                                                              const SamplingGrid& grid, const Shape& volume_shape) {
  std::vector<double> grad(numel(volume_shape), 0.0);
  const std::size_t voxels = numel(volume_shape) / volume_shape[0];
  const std::uint32_t images = volume_shape[0] * views, pixels = grid.height * grid.width;
  for (std::uint32_t image = 0; image < images; ++image)
    for (std::uint32_t i = 0; i < grid.height; ++i)
      for (std::uint32_t j = 0; j < grid.width; ++j) {
        const std::size_t p = std::size_t(image) * pixels + i * grid.width + j;
        const std::size_t base = (image / views) * voxels;
        for_each_corner(sample_voxel(cameras, image, grid, volume_shape, argmax[p], i, j), volume_shape,
                        [&](std::int64_t offset, double w) { grad[base + offset] += w * grad_silhouettes[p]; });
      }
  return grad;
}

}  // namespace ptn::nn
