// perspective_projection: silhouettes of volumes through perspective cameras, the
// projection layer of PTN (perspective_projection_forward.comp and
// _backward.comp; the camera in nn/camera.h, the math in docs/camera.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nn/camera.h"
#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// The cameras a projection takes: every view's inverse camera matrix, repeated for
// each object, as [objects, views, 4, 4] row-major floats.
std::vector<float> projection_cameras(const Camera& camera, std::span<const View> views, std::uint32_t objects);

// silhouettes [B, K, H', W'] = max over the grid's D' depth samples of volume
// [B, 1, D, H, W] sampled trilinearly (zero outside) at the frustum points of
// cameras [B, K, 4, 4]; argmax (B*K*H'*W' uint32) gets the first maximising k.
void perspective_projection_forward(rt::Graph& graph, const TensorView& volume, const TensorView& cameras,
                                    const SamplingGrid& grid, const TensorView& silhouettes, rt::BufferView argmax);

// Bytes of scratch the backward needs for a volume of this shape (24 per voxel, and 4).
std::uint64_t perspective_projection_backward_scratch_bytes(const Shape& volume);

// grad_volume [B, 1, D, H, W] = (or += with accumulate) the gradient of the forward:
// each pixel of grad_silhouettes [B, K, H', W'] goes to the eight trilinear
// corners of its argmax sample. Bit-deterministic: exact integer sums in scratch
// (see the shader). Sums of 2^31 or more give NaN there; a non-finite gradient
// anywhere makes all of grad_volume NaN.
void perspective_projection_backward(rt::Graph& graph, const TensorView& grad_silhouettes, rt::BufferView argmax,
                                     const TensorView& cameras, const SamplingGrid& grid, rt::BufferView scratch,
                                     const TensorView& grad_volume, bool accumulate = false);

// CPU references in double precision, from the definition (every sample visited).
struct ProjectionReference {
  std::vector<double> silhouettes;    // [B, K, H', W']
  std::vector<std::uint32_t> argmax;  // first maximising sample per pixel
};
ProjectionReference perspective_projection_forward_reference(const std::vector<double>& volume,
                                                             const Shape& volume_shape,
                                                             const std::vector<double>& cameras, std::uint32_t views,
                                                             const SamplingGrid& grid);
// The trilinear value of depth sample k of pixel (i, j) of image b * K + view.
double perspective_projection_sample_reference(const std::vector<double>& volume, const Shape& volume_shape,
                                               const std::vector<double>& cameras, std::uint32_t views,
                                               const SamplingGrid& grid, std::uint32_t image, std::uint32_t k,
                                               std::uint32_t i, std::uint32_t j);
// The volume gradient [B, 1, D, H, W], scattered from every pixel.
std::vector<double> perspective_projection_backward_reference(const std::vector<double>& grad_silhouettes,
                                                              const std::vector<std::uint32_t>& argmax,
                                                              const std::vector<double>& cameras, std::uint32_t views,
                                                              const SamplingGrid& grid, const Shape& volume_shape);

}  // namespace ptn::nn
