#include "trainer/export/marching.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "trainer/export/error.h"

namespace ptn::out {
namespace {

// Every directed edge used once, and its reverse once: a closed, consistently wound manifold.
void expect_closed_manifold(const data::Mesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : mesh.triangles) {
    ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [e, count] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (count != 1 || back == directed.end() || back->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << "of " << directed.size() << " directed edges";
  for (const auto& t : mesh.triangles)
    for (auto i : t) ASSERT_LT(i, mesh.vertices.size());
}

// Signed enclosed volume (divergence theorem): positive when triangles face outwards.
double enclosed_volume(const data::Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

// Euler characteristic V - E + F over the vertices the triangles use.
long euler(const data::Mesh& mesh) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::set<std::uint32_t> used;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      used.insert(t[k]);
      edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    }
  return long(used.size()) - long(edges.size()) + long(mesh.triangles.size());
}

// A ball of radius r around c: values crossing 0.5 at the sphere, linear in the signed distance
// over 2 voxels either side (so no edge a surface crosses is clamped), or 0 / 1.
std::vector<float> ball(std::uint32_t n, double r, Eigen::Vector3d c = Eigen::Vector3d::Zero(), bool binary = false) {
  std::vector<float> v(std::size_t{n} * n * n);
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w) {
        const Eigen::Vector3d p(2.0 * d / (n - 1) - 1, 2.0 * h / (n - 1) - 1, 2.0 * w / (n - 1) - 1);
        const double sd = (r - (p - c).norm()) * (n - 1) / 2;
        v[(std::size_t{d} * n + h) * n + w] = binary ? float(sd > 0) : float(std::clamp(0.5 + sd / 4, 0.0, 1.0));
      }
  return v;
}

TEST(MarchingCubes, SphereIsAClosedManifoldWithTheSphereVolume) {
  constexpr std::uint32_t n = 32;
  const double r = 0.7;
  const data::Mesh mesh = marching_cubes(ball(n, r), n);
  ASSERT_FALSE(mesh.empty());
  expect_closed_manifold(mesh);
  EXPECT_EQ(euler(mesh), 2);  // a sphere
  const double exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(enclosed_volume(mesh), exact, 0.01 * exact);
  double worst = 0;
  for (const auto& p : mesh.vertices) worst = std::max(worst, std::fabs(p.cast<double>().norm() - r));
  EXPECT_LT(worst, 0.25 * 2.0 / (n - 1));  // a quarter voxel
  // Outward: each triangle's normal points away from the centre.
  int inward = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    inward += (b - a).cross(c - a).dot(a + b + c) < 0;
  }
  EXPECT_EQ(inward, 0);
}

TEST(MarchingCubes, BinaryBallOffCentreIsClosedAndAboutTheRightSize) {
  constexpr std::uint32_t n = 24;
  const double r = 0.5;
  const data::Mesh mesh = marching_cubes(ball(n, r, {0.2, -0.1, 0.3}, true), n);
  expect_closed_manifold(mesh);
  EXPECT_EQ(euler(mesh), 2);
  const double exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(enclosed_volume(mesh), exact, 0.1 * exact);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.vertices) centroid += p.cast<double>();
  centroid /= double(mesh.vertices.size());
  EXPECT_NEAR(centroid.x(), 0.2, 0.03);  // (d, h, w) are (p0, p1, p2)
  EXPECT_NEAR(centroid.y(), -0.1, 0.03);
  EXPECT_NEAR(centroid.z(), 0.3, 0.03);
}

TEST(MarchingCubes, EmptyVolumeGivesAnEmptyMesh) {
  const std::vector<float> zero(8 * 8 * 8, 0.0f), low(8 * 8 * 8, 0.5f), nan(8 * 8 * 8, std::nanf(""));
  EXPECT_TRUE(marching_cubes(zero, 8).empty());
  EXPECT_TRUE(marching_cubes(low, 8).empty());  // inside means above the iso level
  EXPECT_TRUE(marching_cubes(nan, 8).empty());
  EXPECT_TRUE(marching_cubes(zero, 8).vertices.empty());
}

TEST(MarchingCubes, FullVolumeGivesAClosedBoxHalfAVoxelOutside) {
  constexpr std::uint32_t n = 10;
  const std::vector<float> full(n * n * n, 1.0f);
  const data::Mesh mesh = marching_cubes(full, n);
  expect_closed_manifold(mesh);
  EXPECT_EQ(euler(mesh), 2);
  const double s = 1 + 1.0 / (n - 1);  // index -1/2 and N - 1/2
  Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& p : mesh.vertices) {
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    EXPECT_NEAR(p.cwiseAbs().maxCoeff(), s, 1e-5);  // every vertex on the box
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(lo[a], -s, 1e-5);
    EXPECT_NEAR(hi[a], s, 1e-5);
  }
  // The box, less the chamfers the tetrahedra cut along its edges and corners.
  const double box = 8 * s * s * s;
  EXPECT_LT(enclosed_volume(mesh), box);
  EXPECT_GT(enclosed_volume(mesh), 0.95 * box);
}

TEST(MarchingCubes, SingleVoxelAndDiagonalNeighboursStayManifold) {
  constexpr std::uint32_t n = 4;
  std::vector<float> v(n * n * n, 0.0f);
  v[(1 * n + 1) * n + 1] = 1;
  const data::Mesh one = marching_cubes(v, n);
  expect_closed_manifold(one);
  EXPECT_EQ(euler(one), 2);
  EXPECT_GT(enclosed_volume(one), 0);
  // Touching only along an edge, then only at a corner: the cases marching cubes finds ambiguous.
  v[(2 * n + 2) * n + 1] = 1;
  expect_closed_manifold(marching_cubes(v, n));
  v[(2 * n + 2) * n + 1] = 0, v[(2 * n + 2) * n + 2] = 1;
  expect_closed_manifold(marching_cubes(v, n));
}

TEST(MarchingCubes, NoiseIsClosedManifoldAndDeterministic) {
  constexpr std::uint32_t n = 20;
  std::vector<float> v(n * n * n);
  std::uint32_t seed = 7;
  for (auto& x : v) {
    seed = seed * 1664525u + 1013904223u;
    x = float(seed >> 8) / float(1 << 24);
  }
  const data::Mesh a = marching_cubes(v, n, 0.6f), b = marching_cubes(v, n, 0.6f);
  expect_closed_manifold(a);
  EXPECT_GT(a.triangles.size(), 10000u);
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_GT(enclosed_volume(a), 0);
}

TEST(MarchingCubes, RejectsBadArguments) {
  const std::vector<float> v(27, 1.0f);
  EXPECT_THROW(marching_cubes(v, 4), ExportError);
  EXPECT_THROW(marching_cubes(std::span(v).first(1), 1), ExportError);
  EXPECT_THROW(marching_cubes(v, 3, 0.0f), ExportError);
  EXPECT_THROW(marching_cubes(v, 3, std::nanf("")), ExportError);
  EXPECT_NO_THROW(marching_cubes(v, 3, 0.99f));
}

}  // namespace
}  // namespace ptn::out
