// The data renderer: a mesh seen through the project's one camera (nn/camera.h),
// as an anti-aliased, flat-shaded RGB image on white and a coverage mask.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "nn/camera.h"
#include "trainer/data/image.h"
#include "trainer/data/mesh.h"

namespace ptn::data {

struct RenderOptions {
  std::uint32_t image_size = 64;  // RGB side in pixels; 0 skips the RGB image
  std::uint32_t mask_size = 32;   // mask side (the projector's resolution); 0 skips the mask
  std::uint32_t supersample = 4;  // subpixels per pixel and axis (1 .. 16)
  // Constant lighting, per face, in linear light: colour * (ambient + diffuse * max(0, n . l)).
  float ambient = 0.4f;
  float diffuse = 0.6f;
  // Towards the light in the camera frame (right, down, forward): above, left, behind the camera.
  Eigen::Vector3f light_direction{-0.4f, -0.6f, -0.7f};
  Eigen::Vector3f default_color{0.62f, 0.62f, 0.62f};  // linear RGB for meshes without colours
};

struct RenderedView {
  Image rgb;   // image_size^2 x 3, 8-bit sRGB, white background
  Image mask;  // mask_size^2 x 1, covered fraction * 255
};

// Renders `mesh` (volume frame) from `view`: pixel centres on the align-corners grid of
// docs/camera.md, row 0 at the top, triangles clipped at camera.near.
RenderedView render_view(const Mesh& mesh, const nn::Camera& camera, const nn::View& view,
                         const RenderOptions& options = {});

}  // namespace ptn::data
