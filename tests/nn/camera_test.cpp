// The camera (nn/camera.h): which presets hold the cube [-1, 1]^3 (containment, the Torch
// frustum's cut corners), the default views, matrices that invert, the frames of
// docs/camera.md, and the Torch camera. CPU math only, no device.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/LU>

#include "nn/camera.h"

namespace ptn::test {
namespace {

using nn::CameraPreset;

// The corners of [-1, 1]^3 outside the view's frustum (depth in [near, far], |x|, |y| <= 1).
int corners_outside(const nn::Camera& c, const nn::View& view) {
  int outside = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p(corner & 4 ? 1 : -1, corner & 2 ? 1 : -1, corner & 1 ? 1 : -1);
    const Eigen::Vector4d s = nn::camera_matrix(c, view) * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
    const double z = s[0], eps = 1e-12;
    const bool inside =
        z >= c.near - eps && z <= c.far + eps && std::abs(s[1]) <= z * (1 + eps) && std::abs(s[2]) <= z * (1 + eps);
    outside += inside ? 0 : 1;
  }
  return outside;
}

TEST(Camera, ContainedPresetHoldsTheWholeCubeFromEveryView) {
  const nn::Camera c = nn::camera_preset(CameraPreset::Contained);
  EXPECT_NEAR(c.distance, 3 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.focal, 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c.near, 2 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.far, 4 * std::sqrt(3.0), 1e-12);
  for (const nn::View& v : nn::view_set()) EXPECT_EQ(corners_outside(c, v), 0) << "azimuth " << v.azimuth;
  // The bound holds for any direction, not only for the default elevation.
  for (double elevation : {-90.0, -45.0, 0.0, 10.0, 45.0, 60.0, 90.0})
    for (const nn::View& v : nn::view_set(48, elevation, 7.5))
      EXPECT_EQ(corners_outside(c, v), 0) << "azimuth " << v.azimuth << ", elevation " << elevation;
}

// ptn-reference section 3: the Torch frustum leaves 4 of the 8 corners out, and
// more at some azimuths: 5 at 45 and 6 at 0 (mod 90), where the view runs along a
// diagonal or a face of the cube.
TEST(Camera, OriginalPresetCutsOffCornersOfTheCube) {
  const nn::Camera c = nn::camera_preset(CameraPreset::Original);
  EXPECT_NEAR(c.focal, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(c.distance, std::sqrt(3.0) / 2 + 0.5, 1e-12);
  EXPECT_NEAR(c.near, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(c.far, std::sqrt(3.0) / 2 + std::sqrt(3.0), 1e-12);
  for (const nn::View& v : nn::view_set()) {
    const int mod90 = static_cast<int>(v.azimuth) % 90;
    EXPECT_EQ(corners_outside(c, v), mod90 == 0 ? 6 : mod90 == 45 ? 5 : 4) << "azimuth " << v.azimuth;
  }
}

TEST(Camera, DefaultViewsAreTwentyFourAzimuthsAtThirtyDegrees) {
  const auto views = nn::view_set();
  ASSERT_EQ(views.size(), 24u);
  for (std::size_t k = 0; k < views.size(); ++k) {
    EXPECT_EQ(views[k].azimuth, 15.0 * k);
    EXPECT_EQ(views[k].elevation, 30.0);
  }
}

// Sampling the grid and projecting the sample back agree: the matrices invert.
TEST(Camera, ProjectingAGridSampleGivesBackItsPixelAndDepth) {
  for (CameraPreset preset : {CameraPreset::Contained, CameraPreset::Original}) {
    const nn::Camera c = nn::camera_preset(preset);
    const nn::SamplingGrid grid = nn::sampling_grid(c, 7, 11, 9);
    for (const nn::View& v : nn::view_set(24, -20.0, 17.0)) {
      const Eigen::Matrix4d m = nn::inverse_camera_matrix(c, v);
      EXPECT_LT((nn::camera_matrix(c, v) * m - Eigen::Matrix4d::Identity()).norm(), 1e-12);
      for (std::uint32_t k = 0; k < grid.depth; ++k)
        for (std::uint32_t i = 0; i < grid.height; ++i)
          for (std::uint32_t j = 0; j < grid.width; ++j) {
            const Eigen::Vector4d p = m * grid.point(k, i, j);
            ASSERT_NEAR(p[3], 1.0, 1e-15);
            const nn::ImagePoint q = nn::project(c, v, p.head<3>());
            ASSERT_NEAR(q.column(grid.width), j, 1e-9);
            ASSERT_NEAR(q.row(grid.height), i, 1e-9);
            ASSERT_NEAR(q.z, grid.z(k), 1e-12);
          }
    }
    // Disparity-uniform depths from far (sample 0) to near (the last).
    EXPECT_NEAR(grid.z(0), c.far, 1e-12);
    EXPECT_NEAR(grid.z(grid.depth - 1), c.near, 1e-12);
    EXPECT_NEAR(grid.disparity(3) - grid.disparity(2), grid.disparity(1) - grid.disparity(0), 1e-15);
  }
}

// The frames of docs/camera.md: +h is up (image rows grow downwards), azimuth 0
// looks along +d with +w to the right, and azimuth 90 sees from the +w side.
TEST(Camera, FramesAreTheDocumentedOnes) {
  const nn::Camera c = nn::camera_preset(CameraPreset::Contained);
  const nn::View front{0.0, 0.0};
  EXPECT_LT((nn::camera_position(c, front) - Eigen::Vector3d(-c.distance, 0, 0)).norm(), 1e-12);
  EXPECT_LT(nn::project(c, front, {0, 0.5, 0}).y, 0.0);  // up is towards row 0
  EXPECT_GT(nn::project(c, front, {0, 0, 0.5}).x, 0.0);  // +w to the right
  EXPECT_LT((nn::camera_position(c, {90.0, 0.0}) - Eigen::Vector3d(0, 0, c.distance)).norm(), 1e-12);
  EXPECT_GT(nn::camera_position(c, {0.0, 30.0})[1], 0.0);  // positive elevation looks down from above
  // The camera's axes (right, down, forward) are right-handed: images are not mirrored.
  for (const nn::View& v : nn::view_set(24, 30.0)) {
    const Eigen::Matrix4d m = nn::inverse_camera_matrix(c, v);
    Eigen::Matrix3d axes;
    axes << m.block<3, 1>(0, 2), m.block<3, 1>(0, 1), m.block<3, 1>(0, 0);
    EXPECT_GT(axes.determinant(), 0.0);
  }
}

// The Original preset is the Torch matrix T = E K of train_PTN.lua with image y
// flipped (Torch's rows grow upwards), at Torch's view k = our view k mod 24.
TEST(Camera, OriginalPresetIsTheTorchCameraWithRowsFlipped) {
  const nn::Camera c = nn::camera_preset(CameraPreset::Original);
  for (int vid = 1; vid <= 24; ++vid) {
    const double phi = 30 * std::numbers::pi / 180, theta = -vid * 15 * std::numbers::pi / 180;
    Eigen::Matrix3d azimuth, elevation;
    azimuth << std::cos(theta), 0, -std::sin(theta), 0, 1, 0, std::sin(theta), 0, std::cos(theta);
    elevation << std::cos(phi), std::sin(phi), 0, -std::sin(phi), std::cos(phi), 0, 0, 0, 1;
    const Eigen::Matrix3d r = azimuth * elevation;
    Eigen::Matrix4d e = Eigen::Matrix4d::Identity(), k = Eigen::Matrix4d::Identity();
    e.block<3, 3>(0, 0) = r;
    e.block<3, 1>(0, 3) = -r * Eigen::Vector3d(c.focal + 0.5, 0, 0);
    k(1, 1) = k(2, 2) = 1 / c.focal;
    const Eigen::Matrix4d torch = e * k;
    const Eigen::Matrix4d flip = Eigen::Vector4d(1, -1, 1, 1).asDiagonal();
    const Eigen::Matrix4d ours = nn::inverse_camera_matrix(c, nn::view_set()[vid % 24]);
    EXPECT_LT((ours - torch * flip).norm(), 1e-12) << "view " << vid;
  }
}

}  // namespace
}  // namespace ptn::test
