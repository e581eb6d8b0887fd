// voxel_surface_mesh and render_volume.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <set>

#include "nn/camera.h"
#include "trainer/data/error.h"
#include "trainer/data/render/render.h"
#include "trainer/data/render/voxel_mesh.h"

namespace ptn::data {
namespace {

// Every triangle's normal points away from the centre of the voxel it was made for:
// checked through the centroid of the mesh of a single convex blob.
void expect_outward(const Mesh& m, const Eigen::Vector3f& inside) {
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3 - inside), 0);
  }
}

TEST(VoxelMesh, OneVoxelIsACubeOfTwelveOutwardTriangles) {
  Volume v(5);
  v.at(1, 2, 3) = 1;
  const Mesh m = voxel_surface_mesh(v);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);  // corners shared
  // Voxel (1, 2, 3) of 5 is centred at 2 i / 4 - 1 = (-0.5, 0, 0.5), side 2 / 4 = 0.5.
  const Eigen::Vector3f centre(-0.5f, 0.0f, 0.5f);
  for (const auto& p : m.vertices) EXPECT_NEAR((p - centre).cwiseAbs().maxCoeff(), 0.25f, 1e-6f);
  for (const auto& p : m.vertices) EXPECT_NEAR((p - centre).cwiseAbs().minCoeff(), 0.25f, 1e-6f);
  expect_outward(m, centre);
  // Total area of the faces: 6 * 0.5^2 (tolerance float rounding).
  double area = 0;
  for (const auto& t : m.triangles)
    area += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  EXPECT_NEAR(area, 1.5, 1e-5);
}

TEST(VoxelMesh, TwoAdjacentVoxelsShareNoInnerFace) {
  for (int axis = 0; axis < 3; ++axis) {
    Volume v(4);
    std::array<std::uint32_t, 3> a{1, 1, 1}, b = a;
    b[axis] = 2;
    v.at(a[0], a[1], a[2]) = 1;
    v.at(b[0], b[1], b[2]) = 1;
    const Mesh m = voxel_surface_mesh(v);
    EXPECT_EQ(m.triangles.size(), 20u) << axis;
    EXPECT_EQ(m.vertices.size(), 12u) << axis;
    // The box's centre lies between the voxels: p = 2 * 1.5 / 3 - 1 = 0 along axis.
    Eigen::Vector3f centre = Eigen::Vector3f::Constant(2.0f / 3.0f - 1.0f);
    centre[axis] = 0;
    expect_outward(m, centre);
  }
  // Diagonal neighbours touch along an edge only: all 24 faces stay.
  Volume v(4);
  v.at(1, 1, 1) = v.at(2, 2, 1) = 1;
  EXPECT_EQ(voxel_surface_mesh(v).triangles.size(), 24u);
}

TEST(VoxelMesh, FullVolumeIsItsOuterShellAndClosed) {
  Volume v(6);
  std::fill(v.voxels.begin(), v.voxels.end(), std::uint8_t{1});
  const Mesh m = voxel_surface_mesh(v);
  EXPECT_EQ(m.triangles.size(), 6u * 36u * 2u);
  // Reaches half a voxel beyond the border centres at +-1: 1 + 1 / (N - 1).
  float extent = 0;
  for (const auto& p : m.vertices) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  EXPECT_NEAR(extent, 1.2f, 1e-6f);
  // Closed: every edge is used by exactly two triangles, once in each direction.
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(edges.insert({t[k], t[(k + 1) % 3]}).second);
  for (const auto& [a, b] : edges) EXPECT_TRUE(edges.count({b, a}));
  expect_outward(m, Eigen::Vector3f::Zero());
}

TEST(VoxelMesh, EmptyAndBadVolumes) {
  EXPECT_TRUE(voxel_surface_mesh(Volume(8)).empty());
  EXPECT_THROW(voxel_surface_mesh(Volume(1)), DataError);
  Volume bad(4);
  bad.voxels.resize(10);
  EXPECT_THROW(voxel_surface_mesh(bad), DataError);
}

TEST(VoxelMesh, RenderVolumeShowsTheVoxelsWhereTheCameraSeesThem) {
  Volume v(32);
  // A block in the +w half: seen at azimuth 0, +w is the right of the image.
  for (std::uint32_t d = 12; d < 20; ++d)
    for (std::uint32_t h = 12; h < 20; ++h)
      for (std::uint32_t w = 22; w < 30; ++w) v.at(d, h, w) = 1;
  const auto camera = nn::camera_preset();
  const Image img = render_volume(v, camera, {0, 30}, 64);
  ASSERT_EQ(img.width, 64u);
  ASSERT_EQ(img.channels, 3u);
  // The block's centre p = (2 * 15.5 / 31 - 1, same, 2 * 25.5 / 31 - 1) lands on a grey pixel.
  const Eigen::Vector3d centre(0.0, 0.0, 2 * 25.5 / 31 - 1);
  const auto ip = nn::project(camera, {0, 30}, centre);
  const auto* p = img.at(static_cast<std::uint32_t>(std::lround(ip.row(64))),
                         static_cast<std::uint32_t>(std::lround(ip.column(64))));
  EXPECT_LT(p[0], 230);
  EXPECT_EQ(img.at(32, 10)[0], 255);  // the left half is empty
  // The same as rendering the mesh.
  RenderOptions o;
  o.mask_size = 0;
  EXPECT_EQ(render_view(voxel_surface_mesh(v), camera, {0, 30}, o).rgb.pixels, img.pixels);
}

}  // namespace
}  // namespace ptn::data
