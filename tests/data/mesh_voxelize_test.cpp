// Voxelisation: exact voxel sets derived from the geometry, and the interior rule on the
// cases real meshes bring (open, flipped, overlapping, thin, holed).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <sstream>

#include "trainer/data/error.h"
#include "trainer/data/mesh/voxelize.h"

namespace ptn::data {
namespace {

using Eigen::Vector3f;
constexpr double kPi = std::numbers::pi;

// Box [lo, hi] as 12 triangles; face 2a + s is the side s (0 low, 1 high) across axis a.
Mesh box_mesh(const Vector3f& lo, const Vector3f& hi, int skip_face = -1) {
  Mesh mesh;
  for (int corner = 0; corner < 8; ++corner)
    mesh.vertices.emplace_back(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                               corner & 4 ? hi.z() : lo.z());
  for (int a = 0; a < 3; ++a) {
    for (std::uint32_t s = 0; s < 2; ++s) {
      if (2 * a + static_cast<int>(s) == skip_face) continue;
      const std::uint32_t b = 1u << ((a + 1) % 3), c = 1u << ((a + 2) % 3), base = s << a;
      mesh.triangles.push_back({base, base + b, base + b + c});
      mesh.triangles.push_back({base, base + b + c, base + c});
    }
  }
  return mesh;
}

// A UV sphere with vertices on the sphere: 2 * slices * (stacks - 1) triangles.
Mesh sphere_mesh(float radius, int stacks, int slices) {
  Mesh mesh;
  mesh.vertices.emplace_back(0, radius, 0);
  for (int i = 1; i < stacks; ++i) {
    const double polar = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double azimuth = 2 * kPi * j / slices;
      mesh.vertices.emplace_back(radius * std::sin(polar) * std::cos(azimuth), radius * std::cos(polar),
                                 radius * std::sin(polar) * std::sin(azimuth));
    }
  }
  mesh.vertices.emplace_back(0, -radius, 0);
  const auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices)); };
  const auto south = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  for (int j = 0; j < slices; ++j) {
    mesh.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
    mesh.triangles.push_back({south, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i) {
      mesh.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      mesh.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  return mesh;
}

// A torus around the p1 (up) axis, vertices on its surface.
Mesh torus_mesh(float major, float minor, int around, int tube) {
  Mesh mesh;
  for (int i = 0; i < around; ++i) {
    const double u = 2 * kPi * i / around;
    for (int j = 0; j < tube; ++j) {
      const double v = 2 * kPi * j / tube;
      const double rho = major + minor * std::cos(v);
      mesh.vertices.emplace_back(rho * std::cos(u), minor * std::sin(v), rho * std::sin(u));
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % around) * tube + (j % tube)); };
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < tube; ++j) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

// The continuous voxel coordinate of p: voxel i is the cube [i - 1/2, i + 1/2].
double voxel_coordinate(double p, std::uint32_t n) { return (p + 1) * (n - 1) / 2; }

// The volume with exactly the voxels for which `inside(d, h, w)` holds.
Volume volume_where(std::uint32_t n, const std::function<bool(int, int, int)>& inside) {
  Volume v(n);
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w) v.at(d, h, w) = inside(d, h, w);
  return v;
}

// Voxels whose closed cube meets the box [lo, hi]: per axis, i in [ceil(u_lo - 1/2), floor(u_hi + 1/2)].
// For a convex solid the voxelisation is exactly the voxels whose cube meets it: the surface
// takes those meeting its boundary, and a voxel outside has a separating plane, so at
// least 3 of its 6 directions never reach the solid.
Volume expected_box(const Vector3f& lo, const Vector3f& hi, std::uint32_t n) {
  int first[3], last[3];
  for (int a = 0; a < 3; ++a) {
    first[a] = static_cast<int>(std::ceil(voxel_coordinate(lo[a], n) - 0.5));
    last[a] = static_cast<int>(std::floor(voxel_coordinate(hi[a], n) + 0.5));
  }
  return volume_where(n, [&](int d, int h, int w) {
    return first[0] <= d && d <= last[0] && first[1] <= h && h <= last[1] && first[2] <= w && w <= last[2];
  });
}

// Where two volumes differ, for failure messages.
std::string difference(const Volume& a, const Volume& b) {
  std::size_t count = 0;
  std::ostringstream first;
  for (std::uint32_t d = 0; d < a.size; ++d)
    for (std::uint32_t h = 0; h < a.size; ++h)
      for (std::uint32_t w = 0; w < a.size; ++w)
        if (a.at(d, h, w) != b.at(d, h, w) && count++ == 0)
          first << "(" << d << ", " << h << ", " << w << "): " << int(a.at(d, h, w)) << " vs " << int(b.at(d, h, w));
  std::ostringstream out;
  out << count << " voxels differ, first at " << first.str();
  return out.str();
}

#define EXPECT_SAME_VOLUME(a, b)                               \
  do {                                                         \
    ASSERT_EQ((a).size, (b).size);                             \
    EXPECT_TRUE((a).voxels == (b).voxels) << difference(a, b); \
  } while (0)

TEST(MeshVoxelize, UnitCubeAt32IsTheBlockOfCentresInside) {
  // N = 32: u = (p + 1) * 15.5, so the faces p = -0.5, 0.5 lie at u = 7.75 and 23.25.
  // Centres inside: i = 8 .. 23 (16 per axis). The boundary layer the overlap test adds
  // is the voxels whose cube [i - 1/2, i + 1/2] reaches a face: i = 8 for 7.75 and
  // i = 23 for 23.25, both already inside. So exactly [8, 23]^3, 16^3 = 4096 voxels.
  const Volume v = voxelize_solid(box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f)), 32);
  EXPECT_EQ(v.occupied(), 4096u);
  EXPECT_SAME_VOLUME(v, volume_where(32, [](int d, int h, int w) {
                       return 8 <= std::min({d, h, w}) && std::max({d, h, w}) <= 23;
                     }));
}

TEST(MeshVoxelize, UnitCubeAt30GainsABoundaryLayer) {
  // N = 30: u = (p + 1) * 14.5, faces at u = 7.25 and 21.75. Centres inside: 8 .. 21
  // (14^3 = 2744). Cube 7 = [6.5, 7.5] reaches 7.25 and cube 22 = [21.5, 22.5] reaches
  // 21.75, so the overlap test adds one layer on each side: [7, 22]^3, 16^3 = 4096.
  const Volume v = voxelize_solid(box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f)), 30);
  EXPECT_EQ(v.occupied(), 4096u);
  EXPECT_SAME_VOLUME(v, volume_where(30, [](int d, int h, int w) {
                       return 7 <= std::min({d, h, w}) && std::max({d, h, w}) <= 22;
                     }));
  // The surface alone is the shell of that block, 16^3 - 14^3 voxels.
  EXPECT_EQ(voxelize_surface(box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f)), 30).occupied(),
            4096u - 2744u);
}

TEST(MeshVoxelize, SphereMatchesTheBallVoxelCount) {
  // A UV sphere of radius 0.8 with its vertices on the sphere: the polyhedron P lies in the
  // ball B(0.8) and contains B(0.8 (1 - delta)) with 1 - delta = cos(dpolar + dazimuth), a bound
  // on the angular radius of every face. P is convex, so the voxelisation is the voxels whose
  // cube meets P: every voxel whose cube meets the inner ball, none whose cube misses B(0.8).
  const int stacks = 64, slices = 128;
  const Mesh sphere = sphere_mesh(0.8f, stacks, slices);
  const double inner = 0.8 * std::cos(kPi / stacks + 2 * kPi / slices);
  for (std::uint32_t n : {32u, 128u}) {
    const Volume v = voxelize_solid(sphere, n);
    const double centre = (n - 1) / 2.0, scale = (n - 1) / 2.0;
    std::size_t inner_count = 0, outer_count = 0, centres_inside = 0, wrong = 0;
    for (std::uint32_t d = 0; d < n; ++d)
      for (std::uint32_t h = 0; h < n; ++h)
        for (std::uint32_t w = 0; w < n; ++w) {
          // Distance from the ball's centre to the voxel's cube, and to its centre (voxel units).
          double cube2 = 0, centre2 = 0;
          for (double i : {double(d), double(h), double(w)}) {
            const double off = std::abs(i - centre);
            cube2 += std::pow(std::max(0.0, off - 0.5), 2);
            centre2 += off * off;
          }
          const bool meets_inner = cube2 <= std::pow(inner * scale, 2);
          const bool meets_outer = cube2 <= std::pow(0.8 * scale, 2);
          inner_count += meets_inner;
          outer_count += meets_outer;
          centres_inside += centre2 < std::pow(0.8 * scale, 2);
          wrong += v.at(d, h, w) ? !meets_outer : meets_inner;
        }
    EXPECT_EQ(wrong, 0u) << "N = " << n;
    EXPECT_GE(v.occupied(), inner_count);
    EXPECT_LE(v.occupied(), outer_count);
    // Against the centres inside B(0.8), the half-voxel surface layer adds about 3 t / r of
    // the volume (t ~ 0.6 voxel, r = 0.8 (N - 1) / 2): ~15% at N = 32, under 5% at N = 128.
    const double excess = static_cast<double>(v.occupied()) / static_cast<double>(centres_inside) - 1;
    EXPECT_GT(excess, 0.0) << "N = " << n;
    EXPECT_LT(excess, n == 32 ? 0.20 : 0.05) << "N = " << n;
    std::cout << "sphere r = 0.8, N = " << n << ": " << v.occupied() << " voxels, " << centres_inside
              << " centres inside, ball-meeting cubes " << inner_count << " .. " << outer_count << "\n";
  }
}

TEST(MeshVoxelize, OpenBoxFillsLikeTheClosedOne) {
  // Faces at u = 6.2, 22.475 (x), 6.975, 26.35 (y), 10.075, 20.15 (z): no ties with voxel faces.
  const Vector3f lo(-0.6f, -0.55f, -0.35f), hi(0.45f, 0.7f, 0.3f);
  const Volume expected = expected_box(lo, hi, 32);
  EXPECT_EQ(expected.occupied(), 17u * 20u * 11u);  // x 6..22, y 7..26, z 10..20
  EXPECT_SAME_VOLUME(voxelize_solid(box_mesh(lo, hi), 32), expected);
  for (int face = 0; face < 6; ++face) EXPECT_SAME_VOLUME(voxelize_solid(box_mesh(lo, hi, face), 32), expected);
  // Two open sides are too many: a tube open at both ends stays hollow.
  Mesh tube = box_mesh(lo, hi, 2);
  tube.triangles.erase(tube.triangles.begin() + 4, tube.triangles.begin() + 6);  // drop +y too
  EXPECT_SAME_VOLUME(voxelize_solid(tube, 32), voxelize_surface(tube, 32));
  EXPECT_LT(voxelize_solid(tube, 32).occupied(), expected.occupied());
}

TEST(MeshVoxelize, FlippedAndDuplicatedFacesChangeNothing) {
  const Mesh sphere = sphere_mesh(0.7f, 24, 48);
  const Volume reference = voxelize_solid(sphere, 32);
  Mesh flipped = sphere, mixed = sphere;
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  for (std::size_t i = 0; i < mixed.triangles.size(); i += 2) std::swap(mixed.triangles[i][0], mixed.triangles[i][2]);
  mixed.triangles.insert(mixed.triangles.end(), sphere.triangles.begin(), sphere.triangles.begin() + 500);
  EXPECT_SAME_VOLUME(voxelize_solid(flipped, 32), reference);
  EXPECT_SAME_VOLUME(voxelize_solid(mixed, 32), reference);
  EXPECT_GT(reference.occupied(), 5000u);
}

TEST(MeshVoxelize, InterpenetratingBoxesGiveTheirUnion) {
  // Each box is convex, so it voxelises to its index box (expected_box); their union
  // solid, a cross with faces at no voxel face, voxelises to the union of the two.
  const Vector3f alo(-0.6f, -0.2f, -0.3f), ahi(0.55f, 0.25f, 0.35f);
  const Vector3f blo(-0.15f, -0.7f, -0.45f), bhi(0.2f, 0.65f, 0.1f);
  Mesh both = box_mesh(alo, ahi);
  both.append(box_mesh(blo, bhi));
  const Volume a = expected_box(alo, ahi, 32), b = expected_box(blo, bhi, 32);
  Volume expected(32);
  for (std::size_t i = 0; i < expected.voxels.size(); ++i) expected.voxels[i] = a.voxels[i] | b.voxels[i];
  EXPECT_SAME_VOLUME(voxelize_solid(box_mesh(alo, ahi), 32), a);
  EXPECT_SAME_VOLUME(voxelize_solid(both, 32), expected);
  EXPECT_LT(expected.occupied(), a.occupied() + b.occupied());  // they do overlap
}

TEST(MeshVoxelize, ThinQuadGivesOneLayer) {
  // A square x, z in [-0.5, 0.5] at p1 = 0.1: u_h = 1.1 * 15.5 = 17.05, inside layer 17 only;
  // x and z cover voxels 8 .. 23. Nothing is blocked in more than 2 directions: no interior.
  Mesh quad;
  quad.vertices = {{-0.5f, 0.1f, -0.5f}, {0.5f, 0.1f, -0.5f}, {0.5f, 0.1f, 0.5f}, {-0.5f, 0.1f, 0.5f}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Volume v = voxelize_solid(quad, 32);
  EXPECT_EQ(v.occupied(), 256u);
  EXPECT_SAME_VOLUME(
      v, volume_where(32, [](int d, int h, int w) { return h == 17 && 8 <= d && d <= 23 && 8 <= w && w <= 23; }));
}

TEST(MeshVoxelize, TriangleOnTheFaceBetweenTwoLayersMarksBoth) {
  // N = 33: u = (p + 1) * 16, so p1 = 0.03125 is u_h = 16.5 exactly, the face shared by
  // layers 16 and 17; closed cubes both touch it. x, z in [-0.4, 0.4]: u 9.6 .. 22.4,
  // voxels 10 .. 22. Two layers of 13 x 13.
  Mesh quad;
  quad.vertices = {{-0.4f, 0.03125f, -0.4f}, {0.4f, 0.03125f, -0.4f}, {0.4f, 0.03125f, 0.4f}, {-0.4f, 0.03125f, 0.4f}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Volume v = voxelize_solid(quad, 33);
  EXPECT_EQ(v.occupied(), 338u);
  EXPECT_SAME_VOLUME(v, volume_where(33, [](int d, int h, int w) {
                       return (h == 16 || h == 17) && 10 <= d && d <= 22 && 10 <= w && w <= 22;
                     }));
}

TEST(MeshVoxelize, TorusKeepsItsHoleEmpty) {
  // Torus of radii 0.55 and 0.25 around p1 at N = 32 (one voxel = 2/31 = 0.0645).
  const float major = 0.55f, minor = 0.25f;
  const std::uint32_t n = 32;
  const Volume v = voxelize_solid(torus_mesh(major, minor, 96, 48), n);
  const double voxel = 2.0 / (n - 1);
  std::size_t hole = 0, tube = 0;
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w) {
        const double x = d * voxel - 1, y = h * voxel - 1, z = w * voxel - 1;
        const double rho = std::hypot(x, z), tube_distance = std::hypot(rho - major, y);
        const bool set = v.at(d, h, w);
        if (rho < major - minor - voxel) {  // the hole, a voxel clear of the tube
          EXPECT_FALSE(set) << "hole voxel " << d << " " << h << " " << w;
          ++hole;
        }
        if (tube_distance < minor - 0.005) {  // inside the tube (0.005 > the facets' depth)
          EXPECT_TRUE(set) << "tube voxel " << d << " " << h << " " << w;
          ++tube;
        }
        // Beyond a voxel outside the tube, only the concave inner rim may fill (blocked
        // from above or below and all round): the 5-of-6 rule's one known excess.
        if (set && tube_distance > minor + voxel) {
          EXPECT_TRUE(rho < major && std::abs(y) < minor + voxel) << "stray voxel " << d << " " << h << " " << w;
        }
      }
  EXPECT_GT(hole, 300u);  // the checks above covered a real hole and tube
  EXPECT_GT(tube, 1500u);
}

TEST(MeshVoxelize, PartsOutsideTheGridAreClipped) {
  // x from -1.3 (u = -4.65, outside) to 0.2 (u = 18.6): voxels 0 .. 19; the cut-open end
  // is one open side, so the inside still fills.
  const Vector3f lo(-1.3f, -0.2f, -0.2f), hi(0.2f, 0.2f, 0.2f);
  EXPECT_SAME_VOLUME(voxelize_solid(box_mesh(lo, hi), 32), expected_box(lo, hi, 32));
  EXPECT_EQ(expected_box(lo, hi, 32).occupied(), 20u * 8u * 8u);
  const Mesh far_away = box_mesh(Vector3f::Constant(3), Vector3f::Constant(4));
  EXPECT_EQ(voxelize_solid(far_away, 32).occupied(), 0u);
}

TEST(MeshVoxelize, SmallestGridAndBadInput) {
  // N = 2: voxel centres at -1 and 1, cubes of side 2; the unit cube meets all 8.
  EXPECT_EQ(voxelize_solid(box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f)), 2).occupied(), 8u);
  const Mesh cube = box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f));
  EXPECT_THROW(voxelize_solid(cube, 1), DataError);
  EXPECT_THROW(voxelize_solid(cube, 0), DataError);
  EXPECT_THROW(voxelize_solid(cube, 1025), DataError);
  Mesh bad = cube;
  bad.triangles.push_back({0, 1, 8});
  EXPECT_THROW(voxelize_solid(bad, 32), DataError);
  bad = cube;
  bad.vertices[3].y() = INFINITY;
  EXPECT_THROW(voxelize_solid(bad, 32), DataError);
  EXPECT_EQ(voxelize_solid(Mesh{}, 16).occupied(), 0u);
}

// Timing, not a check: run with --gtest_also_run_disabled_tests --gtest_filter='*Timing*'.
// voxelize: the rule above at 4x the resolution, then a voxel is occupied when at least
// a quarter of its 64 fine voxels are.
TEST(MeshVoxelize, SupersampledUnitCubeIsTheBlockOfCentresInside) {
  // Faces at u = 7.75 and 23.25 cover 3/4 of voxels 8 and 23 and none of 7 and 24.
  const Mesh cube = box_mesh(Vector3f::Constant(-0.5f), Vector3f::Constant(0.5f));
  EXPECT_SAME_VOLUME(voxelize(cube, 32), volume_where(32, [](int d, int h, int w) {
                       return 8 <= std::min({d, h, w}) && std::max({d, h, w}) <= 23;
                     }));
  EXPECT_SAME_VOLUME(voxelize(cube, 32, {1, 0.5f}), voxelize_solid(cube, 32));
  EXPECT_THROW(voxelize(cube, 32, {9, 0.5f}), DataError);
}

TEST(MeshVoxelize, SupersampledSphereIsCloseToTheCentresInside) {
  // The conservative surface shrinks to a quarter voxel: the volume is within 12% of the
  // count of centres inside the ball at N = 32 (a quarter-voxel threshold and an eighth-
  // voxel surface layer add about 3 * 0.375 / 12.4 = 9%); the native rule is 15-20% over.
  const Mesh sphere = sphere_mesh(0.8f, 64, 128);
  const std::uint32_t n = 32;
  const double c = (n - 1) / 2.0, r = 0.8 * (n - 1) / 2.0;
  const Volume inside = volume_where(
      n, [&](int d, int h, int w) { return (d - c) * (d - c) + (h - c) * (h - c) + (w - c) * (w - c) < r * r; });
  const double excess = double(voxelize(sphere, n).occupied()) / double(inside.occupied()) - 1;
  EXPECT_LT(std::abs(excess), 0.12) << excess;
  EXPECT_GT(voxelize_solid(sphere, n).occupied(), voxelize(sphere, n).occupied());
}

TEST(MeshVoxelize, SupersampledThinPartsSurvive) {
  // A quad at u = 15.3 still gives one full layer, and a rod one voxel thick centred on
  // the corner of four voxels (a quarter of each) gives a line of them. Thinner parts may
  // vanish, as they do from the masks, where they cover under a quarter pixel.
  Mesh quad;
  const float p = static_cast<float>(15.3 / 15.5 - 1);
  quad.vertices = {{-0.5f, p, -0.5f}, {0.5f, p, -0.5f}, {0.5f, p, 0.5f}, {-0.5f, p, 0.5f}};
  quad.triangles = {{{0, 1, 2}}, {{0, 2, 3}}};
  const Volume v = voxelize(quad, 32);
  EXPECT_EQ(v.occupied(), 16u * 16u);
  for (std::uint32_t d = 8; d <= 23; ++d) EXPECT_TRUE(v.at(d, 15, 16));
  const float t = 0.5f / 15.5f;
  const Volume rod = voxelize(box_mesh({-t, -0.5f, -t}, {t, 0.5f, t}), 32);
  EXPECT_GE(rod.occupied(), 16u);
  EXPECT_LE(rod.occupied(), 4u * 16u);
}

TEST(MeshVoxelize, DISABLED_TimingOf100kTriangles) {
  const Mesh sphere = sphere_mesh(0.8f, 224, 224);  // 99,904 triangles
  std::cout << sphere.triangles.size() << " triangles\n";
  for (std::uint32_t n : {32u, 128u}) {
    Volume v;
    double best = 1e9;
    for (int run = 0; run < 5; ++run) {
      const auto start = std::chrono::steady_clock::now();
      v = voxelize_solid(sphere, n);
      best =
          std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    EXPECT_GT(v.occupied(), 0u);
    std::cout << "N = " << n << ": best of 5 " << best << " ms, " << v.occupied() << " voxels\n";
  }
}

}  // namespace
}  // namespace ptn::data
