// The separating-axis triangle/box test against an independent reference: clipping the
// triangle by the box's six half-spaces (Sutherland-Hodgman) and seeing if anything is left.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "trainer/data/mesh/triangle_box.h"
#include "trainer/data/rng.h"

namespace ptn::data {
namespace {

using Eigen::Vector3d;

// True if the closed box [-half, half] keeps some point of the (possibly degenerate) triangle.
bool overlaps_by_clipping(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& half) {
  std::vector<Vector3d> polygon = {a, b, c}, next;
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      // Keep side * p[axis] <= half[axis].
      next.clear();
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Vector3d& p = polygon[i];
        const Vector3d& q = polygon[(i + 1) % polygon.size()];
        const double sp = side * p[axis] - half[axis], sq = side * q[axis] - half[axis];
        if (sp <= 0) next.push_back(p);
        if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) next.push_back(p + (q - p) * (sp / (sp - sq)));
      }
      polygon.swap(next);
      if (polygon.empty()) return false;
    }
  }
  return true;
}

Vector3d random_point(Rng& rng, double extent) {
  return {rng.uniform(-extent, extent), rng.uniform(-extent, extent), rng.uniform(-extent, extent)};
}

TEST(MeshTriangleBox, AgreesWithClippingOnRandomTriangles) {
  // Random triangles around a box of half sizes (0.5, 0.3, 0.7): ties have probability zero,
  // so the two tests must agree on every case.
  const Vector3d half(0.5, 0.3, 0.7), centre(0.25, -1.0, 2.0);
  Rng rng(7);
  int overlaps = 0, edge_axis_cases = 0;
  for (int i = 0; i < 20000; ++i) {
    const double extent = i % 2 ? 1.6 : 0.9;
    Vector3d a = random_point(rng, extent), b = random_point(rng, extent), c = random_point(rng, extent);
    if (i % 10 == 0) c = b;                                // a segment
    if (i % 10 == 1) c = a + (b - a) * rng.uniform(0, 1);  // collinear
    const bool expected = overlaps_by_clipping(a, b, c, half);
    ASSERT_EQ(triangle_box_overlap(a + centre, b + centre, c + centre, centre, half), expected) << "case " << i;
    overlaps += expected;
    // Misses that neither the bounding boxes nor the triangle's plane reveal: only the edge axes can.
    const Vector3d n = (b - a).cross(c - a);
    const bool boxes_meet = (a.cwiseMin(b).cwiseMin(c).array() <= half.array()).all() &&
                            (a.cwiseMax(b).cwiseMax(c).array() >= -half.array()).all();
    const bool plane_cuts = std::abs(n.dot(a)) <= half.dot(n.cwiseAbs());
    edge_axis_cases += !expected && boxes_meet && plane_cuts;
  }
  EXPECT_GT(overlaps, 2000);
  EXPECT_LT(overlaps, 18000);
  EXPECT_GT(edge_axis_cases, 100);
}

TEST(MeshTriangleBox, TouchingCounts) {
  const Vector3d zero = Vector3d::Zero(), half = Vector3d::Constant(0.5);
  // A corner of the triangle on the box's corner.
  EXPECT_TRUE(triangle_box_overlap({0.5, 0.5, 0.5}, {1, 2, 1}, {2, 1, 1}, zero, half));
  EXPECT_FALSE(triangle_box_overlap({0.5 + 1e-9, 0.5, 0.5}, {1, 2, 1}, {2, 1, 1}, zero, half));
  // A triangle lying in the plane of a face, and one just beyond it.
  EXPECT_TRUE(triangle_box_overlap({0.5, -2, -2}, {0.5, 2, -2}, {0.5, 0, 3}, zero, half));
  EXPECT_FALSE(triangle_box_overlap({0.5 + 1e-9, -2, -2}, {0.5 + 1e-9, 2, -2}, {0.5 + 1e-9, 0, 3}, zero, half));
  // A big triangle around the box, through its centre: no vertex inside, still overlapping.
  EXPECT_TRUE(triangle_box_overlap({-10, -10, 0.1}, {10, -10, 0.1}, {0, 10, 0.1}, zero, half));
  // A single point inside and outside.
  EXPECT_TRUE(triangle_box_overlap({0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, zero, half));
  EXPECT_FALSE(triangle_box_overlap({0.1, 0.2, 0.6}, {0.1, 0.2, 0.6}, {0.1, 0.2, 0.6}, zero, half));
  // A segment passing the box's edge (x = y = 0.5) diagonally, outside it by 0.01: only an edge axis separates.
  EXPECT_FALSE(triangle_box_overlap({1.01, 0, 0}, {0, 1.01, 0}, {0, 1.01, 0}, zero, half));
  EXPECT_TRUE(triangle_box_overlap({0.99, 0, 0}, {0, 0.99, 0}, {0, 0.99, 0}, zero, half));
}

}  // namespace
}  // namespace ptn::data
