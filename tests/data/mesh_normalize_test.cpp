// Axis conventions and normalisation into [-1, 1]^3.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/mesh/normalize.h"

namespace ptn::data {
namespace {

TEST(MeshNormalize, ShapeNetV2AxesGiveZYMinusX) {
  // docs/camera.md: ShapeNetCore v2 is +Y up, front -Z, and (p0, p1, p2) = (Z, Y, -X).
  const Eigen::Matrix3f m = axes_to_volume("+y", "-z");
  Eigen::Matrix3f expected;
  expected << 0, 0, 1,  //
      0, 1, 0,          //
      -1, 0, 0;
  EXPECT_EQ(m, expected);  // exact: entries are 0 and +-1
  EXPECT_EQ(m.determinant(), 1.0f);
  // The front (-Z) faces -p0, towards the camera of azimuth 0 at (-rho, 0, 0).
  EXPECT_EQ(m * Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(-1, 0, 0));
  EXPECT_EQ(axes_to_volume("Y", "-Z"), expected);  // sign optional, case ignored
}

TEST(MeshNormalize, EveryPerpendicularPairGivesAProperRotation) {
  const char* axes[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  int pairs = 0;
  for (const char* up : axes) {
    for (const char* front : axes) {
      if (std::string(up).substr(1) == std::string(front).substr(1)) {
        EXPECT_THROW(axes_to_volume(up, front), DataError) << up << " " << front;
        continue;
      }
      const Eigen::Matrix3f m = axes_to_volume(up, front);
      const auto axis = [](const char* a) {
        Eigen::Vector3f v = Eigen::Vector3f::Zero();
        v[a[1] - 'x'] = a[0] == '-' ? -1.0f : 1.0f;
        return v;
      };
      EXPECT_EQ(m * axis(up), Eigen::Vector3f(0, 1, 0)) << up << " " << front;
      EXPECT_EQ(m * axis(front), Eigen::Vector3f(-1, 0, 0)) << up << " " << front;
      EXPECT_EQ(m * m.transpose(), Eigen::Matrix3f::Identity());  // exact for a signed permutation
      EXPECT_EQ(m.determinant(), 1.0f) << "a mirror for " << up << " " << front;
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 24);
}

TEST(MeshNormalize, BadAxesThrow) {
  for (const char* bad : {"", "+", "w", "+w", "xx", "+-x", "1"}) {
    EXPECT_THROW(axes_to_volume(bad, "-z"), DataError) << bad;
    EXPECT_THROW(axes_to_volume("+y", bad), DataError) << bad;
  }
  EXPECT_THROW(axes_to_volume("+y", "y"), DataError);
}

TEST(MeshNormalize, TransformMovesEveryVertex) {
  Mesh mesh;
  mesh.vertices = {{1, 2, 3}, {-4, 5, 0.5f}};
  transform_mesh(mesh, axes_to_volume("+y", "-z"));
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3f(3, 2, -1));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3f(0.5f, 5, 4));
}

TEST(MeshNormalize, LongestSideSpansOneMinusMargin) {
  Mesh mesh;
  // A box [2, 6] x [1, 2] x [-3, -2.5] (only its corners matter) and a far vertex no triangle uses.
  mesh.vertices = {{2, 1, -3}, {6, 2, -2.5f}, {2, 2, -2.5f}, {100, 100, 100}};
  mesh.triangles = {{0, 1, 2}};
  normalize_mesh(mesh);
  // Scale 2 * 0.95 / 4 = 0.475 about the centre (4, 1.5, -2.75); tolerance 1e-6.
  const Eigen::Vector3f expected[3] = {
      {-0.95f, -0.2375f, -0.11875f}, {0.95f, 0.2375f, 0.11875f}, {-0.95f, 0.2375f, 0.11875f}};
  for (int i = 0; i < 3; ++i)
    EXPECT_LT((mesh.vertices[i] - expected[i]).cwiseAbs().maxCoeff(), 1e-6f) << i << ": " << mesh.vertices[i];
  EXPECT_LT((mesh.vertices[3] - Eigen::Vector3f(45.6f, 46.7875f, 48.80625f)).cwiseAbs().maxCoeff(), 1e-4f);

  normalize_mesh(mesh, 0.0f);  // already centred: now the longest side is exactly [-1, 1], to 1e-6
  EXPECT_NEAR(mesh.vertices[0].x(), -1.0f, 1e-6f);
  EXPECT_NEAR(mesh.vertices[1].x(), 1.0f, 1e-6f);
  EXPECT_NEAR(mesh.vertices[1].y(), 0.25f, 1e-6f);
}

TEST(MeshNormalize, KeepsFarFromOriginModelsPrecise) {
  Mesh mesh;
  mesh.vertices = {{1e6f, 1e6f, 1e6f}, {1e6f + 2, 1e6f + 1, 1e6f}, {1e6f, 1e6f + 1, 1e6f + 1}};
  mesh.triangles = {{0, 1, 2}};
  normalize_mesh(mesh, 0.5f);  // scale 0.5, centre (1e6 + 1, 1e6 + 0.5, 1e6 + 0.5)
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3f(0.5f, 0.25f, -0.25f));  // exact: all steps are in double
}

TEST(MeshNormalize, RefusesDegenerateInput) {
  Mesh flat;
  flat.vertices = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(normalize_mesh(flat), DataError);  // zero extent
  Mesh empty;
  empty.vertices = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(normalize_mesh(empty), DataError);  // no faces
  Mesh ok;
  ok.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  ok.triangles = {{0, 1, 2}};
  EXPECT_THROW(normalize_mesh(ok, 1.0f), DataError);
  EXPECT_THROW(normalize_mesh(ok, -0.1f), DataError);
  ok.vertices[1].x() = NAN;
  EXPECT_THROW(normalize_mesh(ok), DataError);
}

}  // namespace
}  // namespace ptn::data
