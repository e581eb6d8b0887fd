// A kit of closed, coloured triangle meshes from which the procedural families are
// built. Every part is a closed surface wound counterclockwise seen from outside
// (positive signed volume), so the voxeliser can fill it and the renderer can shade it.
// Coordinates are the volume frame of docs/camera.md: p1 up, the front faces -p0.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "trainer/data/mesh.h"

namespace ptn::data {

using Vec2 = Eigen::Vector2f;
using Vec3 = Eigen::Vector3f;
using Color = Eigen::Vector3f;  // linear RGB in [0, 1]

// An axis-aligned box from its centre and half sizes.
Mesh box(const Vec3& centre, const Vec3& half, const Color& color);
// A box turned by `rotation` about its centre.
Mesh box(const Vec3& centre, const Vec3& half, const Eigen::Matrix3f& rotation, const Color& color);
// A box whose edges parallel to p1 are rounded with `radius` (`segments` per quarter).
Mesh rounded_box(const Vec3& centre, const Vec3& half, float radius, int segments, const Color& color);

// A cone frustum with `sides` sides from the disc of radius ra at a to radius rb at b;
// ra == rb is a cylinder, a zero radius a cone.
Mesh frustum(const Vec3& a, const Vec3& b, float ra, float rb, int sides, const Color& color);
// A cylinder of radius r from a to b.
Mesh cylinder(const Vec3& a, const Vec3& b, float r, int sides, const Color& color);
// An ellipsoid with semi-axes `radii` along p0, p1, p2.
Mesh ellipsoid(const Vec3& centre, const Vec3& radii, const Color& color, int slices = 16, int stacks = 10);
// A sphere of radius r.
Mesh sphere(const Vec3& centre, float r, const Color& color, int slices = 16, int stacks = 10);
// A torus around `axis` through `centre`: tube radius `minor` at distance `major`.
Mesh torus(const Vec3& centre, const Vec3& axis, float major, float minor, const Color& color, int major_segments = 24,
           int minor_segments = 10);

// A simple 2D polygon (either orientation, not self-intersecting) in the (p0, p1)
// plane, extruded along p2 from z0 to z1. Turn it with transformed() for other planes.
Mesh extrusion(std::span<const Vec2> polygon, float z0, float z1, const Color& color);
// A tube of radius r along an open polyline, mitred at the joints, capped at the ends.
Mesh tube(std::span<const Vec3> path, float r, int sides, const Color& color);
// A skin through closed rings of equal vertex count, capped at both ends; each ring
// must be star-shaped around its centroid (a hull, a fuselage, a car body).
Mesh loft(std::span<const std::vector<Vec3>> rings, const Color& color);
// A surface of revolution about the vertical line through `base`: profile points are
// (radius, height) from bottom to top; zero radii close the ends into points.
Mesh lathe(std::span<const Vec2> profile, const Vec3& base, int sides, const Color& color);

// 2D outlines for extrusion() and loft().
// A rectangle of half sizes (hx, hy) with corners rounded by r (r = 0: sharp).
std::vector<Vec2> rounded_rect(float hx, float hy, float r, int segments);
// An ellipse of semi-axes (a, b) with n points, counterclockwise.
std::vector<Vec2> ellipse(float a, float b, int n);
// A ring of 3D points: `outline` placed at p0 = x, (u, v) mapped to (p2, p1) around `centre`.
std::vector<Vec3> ring_at(float x, const Vec2& centre, std::span<const Vec2> outline);

// Applies an affine map to the vertices; a mirroring map also flips the winding.
void transform(Mesh& mesh, const Eigen::Affine3f& t);
// A transformed copy.
Mesh transformed(Mesh mesh, const Eigen::Affine3f& t);
// A copy mirrored across the plane p2 = 0 (for left/right pairs).
Mesh mirrored_p2(Mesh mesh);
// The rotation by `degrees` about `axis` (need not be unit length).
Eigen::Matrix3f rotation(const Vec3& axis, float degrees);

// Lowest and highest corner of the vertices (a single point at the origin when empty).
struct Bounds {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 size() const { return hi - lo; }
};
// The axis-aligned bounding box of a mesh.
Bounds bounds(const Mesh& mesh);
// The signed volume enclosed by the mesh (positive for outward winding).
double signed_volume(const Mesh& mesh);

}  // namespace ptn::data
