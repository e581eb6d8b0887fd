// The one camera of the project (docs/camera.md): the view set, the inverse
// camera matrix of each view, the frustum sampling grid, and the projection of
// volume points to pixels. The projector and the data renderer both use it.
//
// Frames: volume points p = (p0, p1, p2) in [-1, 1]^3 are voxel (d, h, w) by the
// align-corners map; p1 (h) is up; azimuth 0 looks along +p0 (d) with +p2 (w)
// to the right; the azimuth turns the camera counterclockwise seen from above.
// Image x (columns, W) grows to the right, image y (rows, H) downwards.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ptn::nn {

enum class CameraPreset {
  Contained,  // ours: the frustum holds all of [-1, 1]^3 from every direction
  Original,   // the Torch camera of the paper's code (cuts off corners of the cube)
};

// A pinhole camera aimed at the volume centre. A point q from the pinhole, at depth
// z along the axis, is seen at x = f (q . right) / z, y = f (q . down) / z; the
// frustum is |x|, |y| <= 1 between near and far.
struct Camera {
  double focal = 0;     // f
  double distance = 0;  // pinhole to volume centre
  double near = 0;      // depth of the nearest sample
  double far = 0;       // depth of the farthest sample
};

Camera camera_preset(CameraPreset preset = CameraPreset::Contained);

// Where a view looks from, in degrees.
struct View {
  double azimuth = 0;
  double elevation = 0;
};

// Views k = 0 .. count-1 at azimuth step * k and the given elevation.
std::vector<View> view_set(std::uint32_t count = 24, double elevation = 30.0, double step = 15.0);

// The camera's position in volume coordinates.
Eigen::Vector3d camera_position(const Camera& camera, const View& view);

// Inverse camera: maps a frustum sample (z, y z, x z, 1) to (p, 1).
Eigen::Matrix4d inverse_camera_matrix(const Camera& camera, const View& view);
// Camera: maps (p, 1) to (z, y z, x z, 1); the inverse of the above.
Eigen::Matrix4d camera_matrix(const Camera& camera, const View& view);

// Align corners: index i of n (0 .. n-1) sits at -1 + 2 i / (n - 1), for voxels and pixels alike.
double align_corners_to_index(double normalized, std::uint32_t n);
double align_corners_to_normalized(double index, std::uint32_t n);

// Frustum sampling grid: image x, y = linspace(-1, 1) over width, height; depth
// samples uniform in disparity, sample 0 at far and sample depth-1 at near.
struct SamplingGrid {
  std::uint32_t depth = 32;   // D'
  std::uint32_t height = 32;  // H'
  std::uint32_t width = 32;   // W'
  double near = 0, far = 0;

  double x(std::uint32_t j) const { return align_corners_to_normalized(j, width); }
  double y(std::uint32_t i) const { return align_corners_to_normalized(i, height); }
  double disparity(std::uint32_t k) const;
  double z(std::uint32_t k) const { return 1.0 / disparity(k); }
  // The sample point (z, y z, x z, 1) of depth k, row i, column j.
  Eigen::Vector4d point(std::uint32_t k, std::uint32_t i, std::uint32_t j) const;
};

SamplingGrid sampling_grid(const Camera& camera, std::uint32_t depth = 32, std::uint32_t height = 32,
                           std::uint32_t width = 32);

// A volume point seen from a view: normalised image coordinates and depth.
struct ImagePoint {
  double x = 0, y = 0, z = 0;
  // Continuous pixel coordinates: integers are pixel centres (align corners).
  double column(std::uint32_t width) const { return align_corners_to_index(x, width); }
  double row(std::uint32_t height) const { return align_corners_to_index(y, height); }
};

// Projects p (volume coordinates) into the view; z <= 0 is behind the camera.
ImagePoint project(const Camera& camera, const View& view, const Eigen::Vector3d& p);

}  // namespace ptn::nn
