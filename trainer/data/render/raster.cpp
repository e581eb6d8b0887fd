#include "trainer/data/render/raster.h"

#include <cmath>

namespace ptn::data::raster {
namespace {

constexpr double kGuard = 3.0;  // guard band in normalised image coordinates
constexpr int kPlanes = 5;
constexpr int kMaxPolygon = 3 + kPlanes;  // each plane adds at most one vertex

// Signed distance-like value of a point to clipping plane `plane`; >= 0 is inside.
double inside(const CameraPoint& p, int plane, double near) {
  switch (plane) {
    case 0: return p.z - near;
    case 1: return kGuard * p.z - p.X;
    case 2: return kGuard * p.z + p.X;
    case 3: return kGuard * p.z - p.Y;
    default: return kGuard * p.z + p.Y;
  }
}

ScreenTriangle screen(const CameraPoint& a, const CameraPoint& b, const CameraPoint& c, std::uint32_t face) {
  ScreenTriangle t;
  const std::array<const CameraPoint*, 3> p{&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    t.inv_z[k] = 1.0 / p[k]->z;
    t.x[k] = p[k]->X * t.inv_z[k];
    t.y[k] = p[k]->Y * t.inv_z[k];
  }
  t.face = face;
  return t;
}

}  // namespace

void clip_triangle(const std::array<CameraPoint, 3>& points, double near, std::uint32_t face,
                   std::vector<ScreenTriangle>& out) {
  for (const auto& p : points)  // an extreme camera can overflow the transform: nothing to draw
    if (!std::isfinite(p.X) || !std::isfinite(p.Y) || !std::isfinite(p.z)) return;
  bool all_inside = true;
  for (const auto& p : points)
    for (int plane = 0; plane < kPlanes; ++plane) all_inside = all_inside && inside(p, plane, near) >= 0;
  if (all_inside) {  // the common case: no clipping
    out.push_back(screen(points[0], points[1], points[2], face));
    return;
  }
  // Sutherland-Hodgman in camera space, where the planes are planes and lerps are exact.
  std::array<CameraPoint, kMaxPolygon> poly{}, next{};
  int n = 3;
  std::copy(points.begin(), points.end(), poly.begin());
  for (int plane = 0; plane < kPlanes && n > 0; ++plane) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const CameraPoint& p = poly[i];
      const CameraPoint& q = poly[(i + 1) % n];
      const double dp = inside(p, plane, near), dq = inside(q, plane, near);
      if (dp >= 0) next[m++] = p;
      if ((dp >= 0) != (dq >= 0)) {
        const double s = dp / (dp - dq);
        next[m++] = {p.X + s * (q.X - p.X), p.Y + s * (q.Y - p.Y), p.z + s * (q.z - p.z)};
      }
    }
    poly = next;
    n = m;
  }
  for (int i = 1; i + 1 < n; ++i) {
    // Lerped points can fall a rounding error short of the near plane; keep z positive.
    if (poly[0].z <= 0 || poly[i].z <= 0 || poly[i + 1].z <= 0) continue;
    out.push_back(screen(poly[0], poly[i], poly[i + 1], face));
  }
}

}  // namespace ptn::data::raster
