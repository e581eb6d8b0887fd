#include "trainer/data/mesh/triangle_box.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ptn::data {
namespace {

// True if `axis` separates the triangle (already relative to the box centre) from the box.
bool separates(const Eigen::Vector3d& axis, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
               const Eigen::Vector3d& v2, const Eigen::Vector3d& half) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double radius = half.dot(axis.cwiseAbs());  // the box's projected half length
  return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
}

}  // namespace

bool triangle_box_overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  const Eigen::Vector3d v0 = a - centre, v1 = b - centre, v2 = c - centre;
  // The box's face normals: the bounding boxes must overlap.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > half[k] || std::max({v0[k], v1[k], v2[k]}) < -half[k]) return false;
  }
  const Eigen::Vector3d edges[3] = {v1 - v0, v2 - v1, v0 - v2};
  // The triangle's normal; a zero axis (degenerate triangle) never separates.
  if (separates(edges[0].cross(edges[1]), v0, v1, v2, half)) return false;
  // Edge x box axis: for a segment-like triangle these alone complete the test.
  for (const auto& e : edges) {
    for (int k = 0; k < 3; ++k) {
      if (separates(e.cross(Eigen::Vector3d::Unit(k)), v0, v1, v2, half)) return false;
    }
  }
  return true;
}

}  // namespace ptn::data
