// The renderer's rasteriser: triangles clipped in camera space, then scan-converted
// on a supersampled align-corners grid with exact integer edge functions.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace ptn::data::raster {

// A triangle after clipping: normalised image coordinates (docs/camera.md) and 1/depth.
struct ScreenTriangle {
  std::array<double, 3> x{}, y{}, inv_z{};
  std::uint32_t face = 0;
};

// Camera-space point: X = s2, Y = s1, z = s0 of s = C (p, 1), so x = X / z and y = Y / z.
struct CameraPoint {
  double X = 0, Y = 0, z = 0;
};

// Clips a triangle at the plane z = near and at a guard band |x|, |y| <= 3 (beyond every
// pixel footprint, and it bounds the fixed-point coordinates), appending a fan to `out`.
void clip_triangle(const std::array<CameraPoint, 3>& points, double near, std::uint32_t face,
                   std::vector<ScreenTriangle>& out);

// A square grid of `pixels` x `pixels` pixels, each split into supersample^2 subpixels.
// Pixel j is centred at column j, its footprint [j - 1/2, j + 1/2]; subpixel s of it at
// j + (s + 1/2) / supersample - 1/2, so all subpixels form one regular grid of side()
// samples: sample u sits at sample coordinate u.
struct SampleGrid {
  std::uint32_t pixels = 0;
  std::uint32_t supersample = 1;
  std::uint32_t side() const { return pixels * supersample; }
};

// Rounds half away from zero; inline, unlike llround (|v| is bounded by the guard band).
inline std::int64_t round_fixed(double v) { return static_cast<std::int64_t>(v + (v >= 0 ? 0.5 : -0.5)); }

// Calls visit(sample_index, inv_z) for every sample the triangle covers, sample_index =
// row * side + column. Shared edges are covered exactly once (a tie rule on exact integer
// edge functions), and the result does not depend on the vertex order.
template <class Visit>
void rasterize(const ScreenTriangle& t, const SampleGrid& grid, Visit&& visit) {
  constexpr double kSubBits = 256.0;  // fixed point: 1/256 of a sample
  const double to_index = (grid.pixels - 1.0) / 2.0;
  const double ss = grid.supersample;
  std::array<std::int64_t, 3> px{}, py{};
  for (int k = 0; k < 3; ++k) {
    const double u = ((t.x[k] + 1.0) * to_index + 0.5) * ss - 0.5;
    const double v = ((t.y[k] + 1.0) * to_index + 0.5) * ss - 0.5;
    px[k] = round_fixed(u * kSubBits);
    py[k] = round_fixed(v * kSubBits);
  }
  auto cross = [&](int a, int b, int c) {
    return (px[b] - px[a]) * (py[c] - py[a]) - (py[b] - py[a]) * (px[c] - px[a]);
  };
  std::array<int, 3> o{0, 1, 2};
  std::int64_t area = cross(0, 1, 2);
  if (area == 0) return;
  if (area < 0) {  // two-sided: orient every triangle the same way
    std::swap(o[1], o[2]);
    area = -area;
  }
  // Start at the smallest (row, column) vertex so that any vertex order computes alike.
  auto less = [&](int a, int b) { return py[a] != py[b] ? py[a] < py[b] : px[a] < px[b]; };
  while (less(o[1], o[0]) || less(o[2], o[0])) std::rotate(o.begin(), o.begin() + 1, o.end());

  std::array<std::int64_t, 3> ax{}, ay{}, dx{}, dy{}, bias{};
  for (int e = 0; e < 3; ++e) {  // edge e runs from vertex o[e+1] to o[e+2], opposite o[e]
    const int a = o[(e + 1) % 3], b = o[(e + 2) % 3];
    ax[e] = px[a];
    ay[e] = py[a];
    dx[e] = px[b] - px[a];
    dy[e] = py[b] - py[a];
    // Samples exactly on an edge belong to one side only; reversing the edge flips this.
    bias[e] = (dy[e] > 0 || (dy[e] == 0 && dx[e] > 0)) ? 1 : 0;
  }
  const auto [xmin, xmax] = std::minmax({px[0], px[1], px[2]});
  const auto [ymin, ymax] = std::minmax({py[0], py[1], py[2]});
  const double last = grid.side() - 1.0;
  const double u0 = std::max(0.0, std::ceil(xmin / kSubBits)), u1 = std::min(last, std::floor(xmax / kSubBits));
  const double v0 = std::max(0.0, std::ceil(ymin / kSubBits)), v1 = std::min(last, std::floor(ymax / kSubBits));
  if (u0 > u1 || v0 > v1) return;

  // 1/z is affine in screen space; its plane through the (snapped) vertices, per sample.
  const int a = o[0], b = o[1], c = o[2];
  const double ua = px[a] / kSubBits, va = py[a] / kSubBits;
  const double ub = px[b] / kSubBits - ua, vb = py[b] / kSubBits - va;
  const double uc = px[c] / kSubBits - ua, vc = py[c] / kSubBits - va;
  const double wb = t.inv_z[b] - t.inv_z[a], wc = t.inv_z[c] - t.inv_z[a];
  const double det = ub * vc - uc * vb;
  const double gu = (wb * vc - wc * vb) / det, gv = (wc * ub - wb * uc) / det;
  const double g0 = t.inv_z[a] - gu * ua - gv * va;

  const auto side = static_cast<std::size_t>(grid.side());
  const auto iu0 = static_cast<std::int64_t>(u0), iu1 = static_cast<std::int64_t>(u1);
  const auto iv0 = static_cast<std::int64_t>(v0), iv1 = static_cast<std::int64_t>(v1);
  const auto step = static_cast<std::int64_t>(kSubBits);
  std::array<std::int64_t, 3> row{};
  for (int e = 0; e < 3; ++e) row[e] = dx[e] * (iv0 * step - ay[e]) - dy[e] * (iu0 * step - ax[e]) + bias[e];
  for (std::int64_t v = iv0; v <= iv1; ++v) {
    std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    const double wrow = g0 + gv * static_cast<double>(v);
    const std::size_t base = static_cast<std::size_t>(v) * side;
    for (std::int64_t u = iu0; u <= iu1; ++u) {
      if (e0 > 0 && e1 > 0 && e2 > 0) visit(base + static_cast<std::size_t>(u), wrow + gu * static_cast<double>(u));
      e0 -= dy[0] * step;
      e1 -= dy[1] * step;
      e2 -= dy[2] * step;
    }
    for (int e = 0; e < 3; ++e) row[e] += dx[e] * step;
  }
}

}  // namespace ptn::data::raster
