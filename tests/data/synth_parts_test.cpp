// The part kit: every part is closed, wound outwards, and encloses the volume it should.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "trainer/data/synth/parts.h"

namespace ptn::data {
namespace {

const Color kRed(1, 0, 0);

// Closed and consistently wound: every directed edge is matched by its reverse exactly once.
bool closed(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) edges[{t[k], t[(k + 1) % 3]}] += 1;
  }
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    if (n != 1 || back == edges.end() || back->second != 1) return false;
  }
  return !edges.empty();
}

void expect_valid(const Mesh& m) {
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.colors.size(), m.triangles.size());
  for (const auto& c : m.colors) EXPECT_EQ(c, kRed);
  for (const auto& t : m.triangles) {
    for (const auto i : t) ASSERT_LT(i, m.vertices.size());
  }
  EXPECT_TRUE(closed(m));
  EXPECT_GT(signed_volume(m), 0.0);
}

TEST(SynthPartsTest, BoxHasItsVolumeAndBounds) {
  const Mesh m = box(Vec3(1, 2, 3), Vec3(0.5f, 1.0f, 1.5f), kRed);
  expect_valid(m);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(m), 6.0, 1e-5);
  const Bounds b = bounds(m);
  EXPECT_TRUE(b.lo.isApprox(Vec3(0.5f, 1.0f, 1.5f), 1e-6f));
  EXPECT_TRUE(b.hi.isApprox(Vec3(1.5f, 3.0f, 4.5f), 1e-6f));
}

TEST(SynthPartsTest, RotatedBoxKeepsItsVolume) {
  const Mesh m = box(Vec3::Zero(), Vec3(1, 2, 3), rotation(Vec3(1, 1, 0), 37), kRed);
  expect_valid(m);
  EXPECT_NEAR(signed_volume(m), 48.0, 1e-4);  // float vertices: 1e-4 relative is ample
}

TEST(SynthPartsTest, FrustumVolumesMatchThePrismoid) {
  const int n = 12;
  const double polygon = 0.5 * n * std::sin(2 * std::numbers::pi / n);   // area of the unit n-gon
  const Mesh c = cylinder(Vec3(0, 0, 0), Vec3(1, 2, 2), 0.5f, n, kRed);  // axis length 3
  expect_valid(c);
  EXPECT_NEAR(signed_volume(c), polygon * 0.25 * 3.0, 1e-5);
  const Mesh cone = frustum(Vec3(0, 0, 0), Vec3(0, 2, 0), 1.0f, 0.0f, n, kRed);
  expect_valid(cone);
  EXPECT_NEAR(signed_volume(cone), polygon * 2.0 / 3.0, 1e-5);
  // A frustum: h/3 (A1 + A2 + sqrt(A1 A2)).
  const Mesh f = frustum(Vec3(0, 0, 0), Vec3(0, 0, -1), 1.0f, 0.5f, n, kRed);
  expect_valid(f);
  EXPECT_NEAR(signed_volume(f), polygon / 3.0 * (1.0 + 0.25 + 0.5), 1e-5);
}

TEST(SynthPartsTest, EllipsoidAndTorusApproachTheirVolumes) {
  // Inscribed polyhedra fall short of the smooth volume; within 3% at these resolutions.
  const Mesh e = ellipsoid(Vec3(1, 1, 1), Vec3(1, 2, 3), kRed, 32, 20);
  expect_valid(e);
  EXPECT_NEAR(signed_volume(e) / (4.0 / 3.0 * std::numbers::pi * 6.0), 1.0, 0.03);
  const Mesh t = torus(Vec3(0, 1, 0), Vec3(0, 0, 1), 2.0f, 0.5f, kRed, 48, 24);
  expect_valid(t);
  EXPECT_NEAR(signed_volume(t) / (2.0 * std::numbers::pi * std::numbers::pi * 2.0 * 0.25), 1.0, 0.03);
  const Bounds b = bounds(t);
  EXPECT_NEAR(b.hi.z() - b.lo.z(), 1.0f, 1e-5f);  // the torus lies across its axis
  EXPECT_NEAR(b.hi.x(), 2.5f, 1e-5f);
}

TEST(SynthPartsTest, ExtrusionOfANonConvexOutlineIsExact) {
  // An L and the same L clockwise: area 3, depth 2 either way.
  std::vector<Vec2> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int pass = 0; pass < 2; ++pass) {
    const Mesh m = extrusion(l, 0.5f, -1.5f, kRed);
    expect_valid(m);
    EXPECT_NEAR(signed_volume(m), 6.0, 1e-5);
    EXPECT_NEAR(bounds(m).lo.z(), -1.5f, 1e-6f);
    std::reverse(l.begin(), l.end());
  }
  // A comb with deep notches: ear clipping must not cut across them.
  const std::vector<Vec2> comb = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1},
                                  {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  const Mesh c = extrusion(comb, 0, 1, kRed);
  expect_valid(c);
  EXPECT_NEAR(signed_volume(c), 5.0 + 3 * 2.0, 1e-5);
}

TEST(SynthPartsTest, MitredTubeHasTheVolumeOfItsCentreLine) {
  // A mitred joint gains on the outside what it loses on the inside: A * path length.
  const int n = 10;
  const double area = 0.5 * n * std::sin(2 * std::numbers::pi / n) * 0.01;  // r = 0.1
  const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 2)};
  const Mesh t = tube(path, 0.1f, n, kRed);
  expect_valid(t);
  EXPECT_NEAR(signed_volume(t), area * 4.0, 1e-4);
  EXPECT_TRUE(tube(std::vector<Vec3>{Vec3::Zero(), Vec3::Zero()}, 0.1f, n, kRed).empty());  // no length, no tube
}

TEST(SynthPartsTest, LoftAndLatheAreClosed) {
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k < 4; ++k)
    rings.push_back(ring_at(static_cast<float>(k), Vec2(0, 1), rounded_rect(0.5f + 0.1f * k, 0.3f, 0.1f, 3)));
  const Mesh l = loft(rings, kRed);
  expect_valid(l);
  EXPECT_NEAR(bounds(l).hi.z(), 0.8f, 1e-5f);  // outline u runs along p2
  EXPECT_NEAR(bounds(l).hi.y(), 1.3f, 1e-5f);  // outline v along p1
  // A cylinder of radius 1, height 2, as a lathe with a pointed top: 2 n-gon prisms minus nothing.
  const int n = 16;
  const double polygon = 0.5 * n * std::sin(2 * std::numbers::pi / n);
  const std::vector<Vec2> profile = {{1, 0}, {1, 2}, {0, 3}};
  const Mesh v = lathe(profile, Vec3(0, 1, 0), n, kRed);
  expect_valid(v);
  EXPECT_NEAR(signed_volume(v), polygon * (2.0 + 1.0 / 3.0), 1e-4);
  EXPECT_NEAR(bounds(v).lo.y(), 1.0f, 1e-6f);
  EXPECT_NEAR(bounds(v).hi.y(), 4.0f, 1e-6f);
}

TEST(SynthPartsTest, RoundedBoxIsSmallerThanItsBox) {
  const Mesh m = rounded_box(Vec3::Zero(), Vec3(1, 0.5f, 1), 0.2f, 4, kRed);
  expect_valid(m);
  const double full = 4.0, corners = 4 * (0.04 - std::numbers::pi * 0.01);  // per unit height: 4 r^2 (1 - pi/4)
  EXPECT_NEAR(signed_volume(m), full - corners, 5e-3);                      // 16 chords of the arcs lose 3.2e-3
}

TEST(SynthPartsTest, MirroringKeepsTheWindingOutward) {
  const Mesh part = box(Vec3(0, 0, 1), Vec3(0.1f, 0.2f, 0.3f), kRed);
  const Mesh mirrored = mirrored_p2(part);
  expect_valid(mirrored);
  EXPECT_NEAR(bounds(mirrored).hi.z(), -0.7f, 1e-6f);
  EXPECT_NEAR(signed_volume(mirrored), signed_volume(part), 1e-6);
  Mesh both = part;
  both.append(mirrored);
  EXPECT_TRUE(closed(both));
  EXPECT_EQ(both.colors.size(), both.triangles.size());
}

}  // namespace
}  // namespace ptn::data
