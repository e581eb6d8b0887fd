// render_view: geometry through nn::camera, anti-aliasing, clipping, shading, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>

#include "nn/camera.h"
#include "trainer/data/error.h"
#include "trainer/data/render/render.h"

namespace ptn::data {
namespace {

// An axis-aligned box as 12 triangles (outward winding), one colour per triangle if given.
Mesh box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

Mesh cube(float half = 1.0f) { return box(Eigen::Vector3f::Constant(-half), Eigen::Vector3f::Constant(half)); }

// A UV sphere of radius r with 2 * lon * (lat - 1) triangles.
Mesh sphere(float r, int lat, int lon) {
  Mesh m;
  m.vertices.emplace_back(0.0f, r, 0.0f);
  for (int i = 1; i < lat; ++i) {
    const double t = std::numbers::pi * i / lat;
    for (int j = 0; j < lon; ++j) {
      const double p = 2 * std::numbers::pi * j / lon;
      m.vertices.emplace_back(float(r * std::sin(t) * std::cos(p)), float(r * std::cos(t)),
                              float(r * std::sin(t) * std::sin(p)));
    }
  }
  m.vertices.emplace_back(0.0f, -r, 0.0f);
  const auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * lon + (j % lon)); };
  const auto bottom = std::uint32_t(m.vertices.size() - 1);
  for (int j = 0; j < lon; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    m.triangles.push_back({bottom, ring(lat - 1, j + 1), ring(lat - 1, j)});
    for (int i = 1; i + 1 < lat; ++i) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  return m;
}

double mask_area(const Image& mask) {
  double sum = 0;
  for (auto v : mask.pixels) sum += v;
  return sum / 255.0;
}

// Area (pixel units) of the convex hull of the 8 corners of [-h, h]^3 seen at `size`.
double projected_hull_area(const nn::Camera& camera, const nn::View& view, double h, std::uint32_t size) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
    const auto ip = nn::project(camera, view, p);
    pts.emplace_back(ip.column(size), ip.row(size));
  }
  std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull;  // Andrew's monotone chain
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (const auto& p : pts) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0) hull.pop_back();
      hull.push_back(p);
    }
    hull.pop_back();
    std::reverse(pts.begin(), pts.end());
  }
  double area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return std::abs(area) / 2;
}

TEST(RenderView, CubeMaskAreaIsTheProjectedHullArea) {
  const auto camera = nn::camera_preset();
  RenderOptions o;
  o.image_size = 0;
  o.mask_size = 64;
  o.supersample = 8;
  for (const double h : {1.0, 0.5}) {
    for (const nn::View view :
         {nn::View{0, 30}, nn::View{45, 30}, nn::View{75, 30}, nn::View{200, -50}, nn::View{10, 89}}) {
      const double expected = projected_hull_area(camera, view, h, o.mask_size);
      const double got = mask_area(render_view(cube(float(h)), camera, view, o).mask);
      // Tolerance 0.5%: subpixel quantisation along ~200 edge pixels and 8-bit rounding.
      EXPECT_NEAR(got, expected, 0.005 * expected) << "half " << h << " azimuth " << view.azimuth;
    }
  }
}

TEST(RenderView, SmallShapeLandsWhereTheCameraProjectsIt) {
  const auto camera = nn::camera_preset();
  const Eigen::Vector3f centre(0.3f, -0.4f, 0.5f);
  Mesh m = box(centre.array() - 0.08f, centre.array() + 0.08f);
  m.colors.assign(m.triangles.size(), Eigen::Vector3f::Zero());
  RenderOptions o;
  o.supersample = 8;  // the shape is ~2 mask pixels wide: keep the sampling error near 1/16 pixel
  for (const auto& view : nn::view_set(24)) {
    const auto out = render_view(m, camera, view, o);
    const auto ip = nn::project(camera, view, centre.cast<double>());
    // Mask: weighted centroid; tolerance 0.1 pixel (sampling error, and perspective shifts it by ~0.01).
    double sum = 0, sr = 0, sc = 0;
    for (std::uint32_t r = 0; r < out.mask.height; ++r)
      for (std::uint32_t c = 0; c < out.mask.width; ++c) {
        const double w = *out.mask.at(r, c);
        sum += w, sr += w * r, sc += w * c;
      }
    ASSERT_GT(sum, 0) << view.azimuth;
    EXPECT_NEAR(sr / sum, ip.row(32), 0.1) << view.azimuth;
    EXPECT_NEAR(sc / sum, ip.column(32), 0.1) << view.azimuth;
    // RGB of a black box on white: coverage is 1 - linear value. Centroid on its own
    // 64-pixel grid, same tolerance.
    sum = sr = sc = 0;
    for (std::uint32_t r = 0; r < out.rgb.height; ++r)
      for (std::uint32_t c = 0; c < out.rgb.width; ++c) {
        const double s = out.rgb.at(r, c)[0] / 255.0;
        const double w = 1 - (s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
        sum += w, sr += w * r, sc += w * c;
      }
    ASSERT_GT(sum, 0);
    EXPECT_NEAR(sr / sum, ip.row(64), 0.1) << view.azimuth;
    EXPECT_NEAR(sc / sum, ip.column(64), 0.1) << view.azimuth;
  }
}

TEST(RenderView, ReversedWindingAndRotatedVerticesGiveIdenticalImages) {
  Mesh m = sphere(0.8f, 12, 20);
  m.append(box({-0.9f, -0.2f, -0.9f}, {0.9f, 0.1f, 0.9f}));
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    m.colors.emplace_back(0.1f * (t % 7), 0.5f, 0.9f - 0.1f * (t % 5));
  Mesh reversed = m, rotated = m;
  for (auto& t : reversed.triangles) std::swap(t[1], t[2]);
  for (auto& t : rotated.triangles) t = {t[2], t[1], t[0]};
  const auto camera = nn::camera_preset();
  for (const nn::View view : {nn::View{0, 30}, nn::View{105, 30}, nn::View{300, -20}}) {
    const auto a = render_view(m, camera, view), b = render_view(reversed, camera, view),
               c = render_view(rotated, camera, view);
    EXPECT_EQ(a.rgb.pixels, b.rgb.pixels);
    EXPECT_EQ(a.mask.pixels, b.mask.pixels);
    EXPECT_EQ(a.rgb.pixels, c.rgb.pixels);
    EXPECT_EQ(a.mask.pixels, c.mask.pixels);
  }
}

TEST(RenderView, IsDeterministic) {
  const Mesh m = sphere(0.9f, 20, 30);
  const auto camera = nn::camera_preset();
  const auto a = render_view(m, camera, {37, 30}), b = render_view(m, camera, {37, 30});
  EXPECT_EQ(a.rgb.pixels, b.rgb.pixels);
  EXPECT_EQ(a.mask.pixels, b.mask.pixels);
  // And the view matters.
  EXPECT_NE(a.rgb.pixels, render_view(m, camera, {52, 30}).rgb.pixels);
}

TEST(RenderView, ShapesAndSizesOfTheOutputs) {
  RenderOptions o;
  o.image_size = 40;
  o.mask_size = 17;
  const auto out = render_view(cube(0.5f), nn::camera_preset(), {0, 30}, o);
  EXPECT_EQ(out.rgb.width, 40u);
  EXPECT_EQ(out.rgb.height, 40u);
  EXPECT_EQ(out.rgb.channels, 3u);
  EXPECT_EQ(out.mask.width, 17u);
  EXPECT_EQ(out.mask.channels, 1u);
  // Corners are background: white RGB, empty mask.
  EXPECT_EQ(out.rgb.at(0, 0)[0], 255);
  EXPECT_EQ(out.rgb.at(39, 39)[2], 255);
  EXPECT_EQ(*out.mask.at(0, 0), 0);
  EXPECT_EQ(*out.mask.at(8, 8), 255);  // the centre is inside
  o.mask_size = 0;
  EXPECT_TRUE(render_view(cube(0.5f), nn::camera_preset(), {0, 30}, o).mask.pixels.empty());
}

TEST(RenderView, AntiAliasedEdgesHaveIntermediateValues) {
  const auto out = render_view(cube(0.6f), nn::camera_preset(), {20, 30});
  int partial_mask = 0, partial_rgb = 0, full = 0;
  for (auto v : out.mask.pixels) partial_mask += v > 0 && v < 255, full += v == 255;
  // Values between the darkest face and white occur only along edges (and face borders).
  for (std::size_t i = 0; i < out.rgb.pixels.size(); i += 3)
    partial_rgb += out.rgb.pixels[i] > 200 && out.rgb.pixels[i] < 250;
  EXPECT_GT(partial_mask, 20);
  EXPECT_GT(full, 100);
  EXPECT_GT(partial_rgb, 20);
  // Supersample 1 is point sampling: only 0 and 255.
  RenderOptions o;
  o.supersample = 1;
  for (auto v : render_view(cube(0.6f), nn::camera_preset(), {20, 30}, o).mask.pixels) ASSERT_TRUE(v == 0 || v == 255);
}

TEST(RenderView, DefaultCameraSeesTheWholeCubeInsideTheOuterRing) {
  const auto camera = nn::camera_preset();
  const Mesh m = cube();
  for (const auto& view : nn::view_set(24)) {
    RenderOptions o;
    o.image_size = 0;
    o.supersample = 1;  // point samples at the pixel centres: the cube reaches 99.5% of x = +-1
    const Image mask = render_view(m, camera, view, o).mask;
    o.supersample = 8;
    const Image aa = render_view(m, camera, view, o).mask;
    for (std::uint32_t i = 0; i < 32; ++i) {
      for (const auto& [r, c] : {std::pair{0u, i}, std::pair{31u, i}, std::pair{i, 0u}, std::pair{i, 31u}}) {
        ASSERT_EQ(*mask.at(r, c), 0) << "view " << view.azimuth << " pixel " << r << "," << c;
        // The ring's footprints reach beyond x = +-1, so at most a sliver of them is covered.
        ASSERT_LT(*aa.at(r, c), 128) << "view " << view.azimuth << " pixel " << r << "," << c;
      }
    }
    // Nothing is cut off: the mask holds the whole projected cube (tolerance 1% at 32 px).
    const double expected = projected_hull_area(camera, view, 1.0, 32);
    EXPECT_NEAR(mask_area(aa), expected, 0.01 * expected) << view.azimuth;
  }
}

TEST(RenderView, ClipsTrianglesAtTheNearPlane) {
  // Torch camera, azimuth 0: at (-1.366, 0, 0) looking along +p0, near plane at p0 = -0.5.
  const auto camera = nn::camera_preset(nn::CameraPreset::Original);
  const nn::View view{0, 0};
  const double near_p0 = -camera.distance + camera.near;
  auto floor = [](float d0, float d1) {
    Mesh m;
    m.vertices = {{d0, -0.3f, -0.4f}, {d1, -0.3f, -0.4f}, {d1, -0.3f, 0.4f}, {d0, -0.3f, 0.4f}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
  };
  RenderOptions o;
  o.image_size = 0;
  o.mask_size = 64;
  const Image crossing = render_view(floor(-1.3f, 0.5f), camera, view, o).mask;
  const Image cut = render_view(floor(float(near_p0), 0.5f), camera, view, o).mask;
  ASSERT_GT(mask_area(crossing), 50);  // not dropped
  double diff = 0;
  for (std::size_t i = 0; i < cut.pixels.size(); ++i) diff += std::abs(crossing.pixels[i] - cut.pixels[i]);
  // Same visible polygon; only the snapped fan triangulation differs (tolerance 1 pixel of area).
  EXPECT_LE(diff / 255, 1.0);
  // A mesh wholly behind the camera leaves nothing.
  EXPECT_EQ(mask_area(render_view(floor(-5.0f, -2.0f), camera, view, o).mask), 0.0);
}

TEST(RenderView, FlatShadingInLinearLightEncodedAsSrgb) {
  // A square facing the camera at azimuth 0 (normal -p0), 0.5 thick in the middle of the image.
  Mesh m;
  m.vertices = {{0, -0.5f, -0.5f}, {0, 0.5f, -0.5f}, {0, 0.5f, 0.5f}, {0, -0.5f, 0.5f}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.colors = {{1, 0.5f, 0}, {1, 0.5f, 0}};
  RenderOptions o;
  o.ambient = 0;
  o.diffuse = 1;
  o.light_direction = {0, 0, -1};  // from the camera: n . l = 1
  const nn::View view{0, 0};
  const auto camera = nn::camera_preset();
  const Image lit = render_view(m, camera, view, o).rgb;
  // Linear 1 -> 255, 0.5 -> 188 (sRGB 0.7354), 0 -> 0; exact, as no subpixel is uncovered.
  EXPECT_EQ(lit.at(32, 32)[0], 255);
  EXPECT_EQ(lit.at(32, 32)[1], 188);
  EXPECT_EQ(lit.at(32, 32)[2], 0);
  // Light from the side: only ambient is left. 0.25 * 1 -> sRGB 0.5371 -> 137.
  o.ambient = 0.25f;
  o.light_direction = {1, 0, 0};
  m.colors.clear();
  o.default_color = {1, 1, 1};
  const Image side = render_view(m, camera, view, o).rgb;
  EXPECT_EQ(side.at(32, 32)[0], 137);
  EXPECT_EQ(side.at(32, 32)[2], 137);
  // Two-sided: seen from behind, the same shade.
  const Image back = render_view(m, camera, {180, 0}, o).rgb;
  EXPECT_EQ(back.at(32, 32)[1], 137);
}

TEST(RenderView, NearerFacesHideFartherOnes) {
  const auto camera = nn::camera_preset();
  Mesh m = box({-0.8f, -0.2f, -0.2f}, {-0.6f, 0.2f, 0.2f});  // near the camera at azimuth 0
  const std::size_t near_faces = m.triangles.size();
  m.append(box({0.2f, -0.6f, -0.6f}, {0.6f, 0.6f, 0.6f}));  // behind it, larger
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    m.colors.push_back(t < near_faces ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 0, 1));
  for (bool reverse_order : {false, true}) {
    Mesh drawn = m;
    if (reverse_order) {
      std::reverse(drawn.triangles.begin(), drawn.triangles.end());
      std::reverse(drawn.colors.begin(), drawn.colors.end());
    }
    const Image rgb = render_view(drawn, camera, {0, 0}).rgb;
    EXPECT_GT(rgb.at(32, 32)[0], 100);  // red in front
    EXPECT_EQ(rgb.at(32, 32)[2], 0);
    EXPECT_GT(rgb.at(32, 24)[2], 100);  // blue beside it
    EXPECT_EQ(rgb.at(32, 24)[0], 0);
  }
}

TEST(RenderView, BadInputThrowsDataError) {
  const auto camera = nn::camera_preset();
  Mesh m = cube();
  m.triangles.push_back({0, 1, 8});
  EXPECT_THROW(render_view(m, camera, {}), DataError);
  m = cube();
  m.vertices[3].x() = std::nanf("");
  EXPECT_THROW(render_view(m, camera, {}), DataError);
  m = cube();
  m.colors.resize(3);
  EXPECT_THROW(render_view(m, camera, {}), DataError);
  RenderOptions o;
  o.supersample = 0;
  EXPECT_THROW(render_view(cube(), camera, {}, o), DataError);
  o.supersample = 4;
  o.image_size = 100000;
  EXPECT_THROW(render_view(cube(), camera, {}, o), DataError);
  o.image_size = 1;
  EXPECT_THROW(render_view(cube(), camera, {}, o), DataError);
  EXPECT_THROW(render_view(cube(), nn::Camera{}, {}), DataError);
  try {
    render_view(cube(), camera, {}, o);
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("render"), std::string::npos);
  }
  // A camera so far away that the transform overflows draws nothing, and does not crash.
  nn::Camera far_away = camera;
  far_away.distance = 1e308;
  EXPECT_EQ(mask_area(render_view(cube(), far_away, {}).mask), 0.0);
  // Huge but finite coordinates are clipped, not overflowed.
  m = cube();
  m.vertices[0] = {-1e30f, 1e30f, 3e30f};
  const auto out = render_view(m, camera, {});
  EXPECT_EQ(out.mask.width, 32u);
}

TEST(RenderView, TwentyFourViewsOfTenThousandTriangles) {
  const Mesh m = sphere(1.0f, 51, 100);  // 10000 triangles
  ASSERT_EQ(m.triangles.size(), 10000u);
  const auto camera = nn::camera_preset();
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  double area = 0;
  for (const auto& view : nn::view_set(24)) area += mask_area(render_view(m, camera, view).mask);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double cpu_ms = 1000.0 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::printf(
      "[ timing ] 24 views, 10000 triangles, 64 px RGB + 32 px mask, supersample 4: %.1f ms wall, %.1f ms CPU\n", ms,
      cpu_ms);
  RecordProperty("ms_24_views", static_cast<int>(ms));
  // A centred unit sphere is a disk of radius f tan(asin(1 / rho)) in x, 8.598 px at 32 px;
  // the inscribed polyhedron is a little smaller (tolerance 1%).
  const double radius = camera.focal * std::tan(std::asin(1.0 / camera.distance)) * 15.5;
  EXPECT_NEAR(area / 24, std::numbers::pi * radius * radius, 0.01 * std::numbers::pi * radius * radius);
}

}  // namespace
}  // namespace ptn::data
