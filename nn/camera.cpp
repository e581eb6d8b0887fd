#include "nn/camera.h"

#include <cmath>
#include <numbers>

namespace ptn::nn {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// The camera's axes in volume coordinates: forward (towards the centre), image
// down (+y) and image right (+x); right x down = forward, so images are not mirrored.
struct Basis {
  Eigen::Vector3d forward, down, right;
};

Basis basis(const View& view) {
  const double ca = std::cos(radians(view.azimuth)), sa = std::sin(radians(view.azimuth));
  const double ce = std::cos(radians(view.elevation)), se = std::sin(radians(view.elevation));
  return {{ca * ce, -se, -sa * ce}, {-ca * se, -ce, sa * se}, {sa, 0.0, ca}};
}

}  // namespace

Camera camera_preset(CameraPreset preset) {
  Camera c;
  if (preset == CameraPreset::Original) {
    // nips16_PTN train_PTN.lua and ptnbhwd PerspectiveGridGenerator.lua.
    c.focal = std::sqrt(3.0) / 2.0;
    c.distance = c.focal + 0.5;
    c.near = c.focal;
    c.far = c.focal + std::sqrt(3.0);
    return c;
  }
  // The ball of radius sqrt(3) holding the cube, seen from three radii away, touches
  // the four side planes (half-angle asin(1/3)) and the near and far planes (docs/camera.md).
  const double radius = std::sqrt(3.0);
  c.distance = 3.0 * radius;
  c.focal = std::sqrt(c.distance * c.distance / (radius * radius) - 1.0);  // cot(asin(radius / distance))
  c.near = c.distance - radius;
  c.far = c.distance + radius;
  return c;
}

std::vector<View> view_set(std::uint32_t count, double elevation, double step) {
  std::vector<View> views(count);
  for (std::uint32_t k = 0; k < count; ++k) views[k] = {step * k, elevation};
  return views;
}

Eigen::Vector3d camera_position(const Camera& camera, const View& view) {
  return -camera.distance * basis(view).forward;
}

Eigen::Matrix4d inverse_camera_matrix(const Camera& camera, const View& view) {
  const Basis b = basis(view);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = b.forward;
  m.block<3, 1>(0, 1) = b.down / camera.focal;
  m.block<3, 1>(0, 2) = b.right / camera.focal;
  m.block<3, 1>(0, 3) = camera_position(camera, view);
  return m;
}

Eigen::Matrix4d camera_matrix(const Camera& camera, const View& view) {
  // The basis is orthonormal, so the 3x3 part inverts by transposing (and undoing 1/f).
  const Basis b = basis(view);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = b.forward.transpose();
  m.block<1, 3>(1, 0) = camera.focal * b.down.transpose();
  m.block<1, 3>(2, 0) = camera.focal * b.right.transpose();
  m.block<3, 1>(0, 3) = -m.block<3, 3>(0, 0) * camera_position(camera, view);
  return m;
}

double align_corners_to_index(double normalized, std::uint32_t n) { return (normalized + 1.0) * (n - 1.0) / 2.0; }

double align_corners_to_normalized(double index, std::uint32_t n) { return 2.0 * index / (n - 1.0) - 1.0; }

double SamplingGrid::disparity(std::uint32_t k) const {
  return 1.0 / far + k * (1.0 / near - 1.0 / far) / (depth - 1.0);
}

Eigen::Vector4d SamplingGrid::point(std::uint32_t k, std::uint32_t i, std::uint32_t j) const {
  const double zk = z(k);
  return {zk, y(i) * zk, x(j) * zk, 1.0};
}

SamplingGrid sampling_grid(const Camera& camera, std::uint32_t depth, std::uint32_t height, std::uint32_t width) {
  return {depth, height, width, camera.near, camera.far};
}

ImagePoint project(const Camera& camera, const View& view, const Eigen::Vector3d& p) {
  const Eigen::Vector4d s = camera_matrix(camera, view) * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
  return {s[2] / s[0], s[1] / s[0], s[0]};
}

}  // namespace ptn::nn
