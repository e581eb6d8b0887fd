#include "trainer/data/synth/parts.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ptn::data {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::uint32_t add_vertex(Mesh& m, const Vec3& p) {
  m.vertices.push_back(p);
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

void add_triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) { m.triangles.push_back({a, b, c}); }

void paint(Mesh& m, const Color& color) { m.colors.assign(m.triangles.size(), color); }

// Reverses every triangle when the enclosed volume comes out negative, so that the
// builders below only need a consistent winding, not the outward one.
void orient_outward(Mesh& m) {
  if (signed_volume(m) >= 0) return;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

// Connects consecutive rings (all of the same size, or a single point for a pole)
// with quads or fans, and closes open ends with a fan around the ring's centroid.
// `wrap` joins the last ring to the first instead (a torus). The winding only has
// to be consistent; orient_outward() fixes its sign.
Mesh skin(const std::vector<std::vector<Vec3>>& rings, bool wrap, const Color& color) {
  Mesh m;
  std::vector<std::vector<std::uint32_t>> ids;
  for (const auto& ring : rings) {
    std::vector<std::uint32_t> row;
    for (const auto& p : ring) row.push_back(add_vertex(m, p));
    ids.push_back(std::move(row));
  }
  const std::size_t count = rings.size();
  const std::size_t links = wrap ? count : count - 1;
  for (std::size_t k = 0; k < links; ++k) {
    const auto& a = ids[k];
    const auto& b = ids[(k + 1) % count];
    if (a.size() == 1 && b.size() == 1) continue;
    if (a.size() == 1) {
      for (std::size_t i = 0; i < b.size(); ++i) add_triangle(m, a[0], b[(i + 1) % b.size()], b[i]);
    } else if (b.size() == 1) {
      for (std::size_t i = 0; i < a.size(); ++i) add_triangle(m, a[i], a[(i + 1) % a.size()], b[0]);
    } else {
      const std::size_t n = a.size();
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        add_triangle(m, a[i], a[j], b[j]);
        add_triangle(m, a[i], b[j], b[i]);
      }
    }
  }
  if (!wrap) {
    auto centroid = [&](std::size_t k) {
      Vec3 c = Vec3::Zero();
      for (const auto& p : rings[k]) c += p;
      return Vec3(c / static_cast<float>(rings[k].size()));
    };
    if (ids.front().size() > 1) {
      const auto& a = ids.front();
      const std::uint32_t c = add_vertex(m, centroid(0));
      for (std::size_t i = 0; i < a.size(); ++i) add_triangle(m, c, a[(i + 1) % a.size()], a[i]);
    }
    if (ids.back().size() > 1) {
      const auto& b = ids.back();
      const std::uint32_t c = add_vertex(m, centroid(count - 1));
      for (std::size_t i = 0; i < b.size(); ++i) add_triangle(m, c, b[i], b[(i + 1) % b.size()]);
    }
  }
  orient_outward(m);
  paint(m, color);
  return m;
}

// Two unit vectors u, v with u x v = d (d unit).
void basis(const Vec3& d, Vec3& u, Vec3& v) {
  const Vec3 helper = std::abs(d.x()) < 0.9f ? Vec3::UnitX() : Vec3::UnitY();
  u = d.cross(helper).normalized();
  v = d.cross(u);
}

std::vector<Vec3> circle(const Vec3& centre, const Vec3& u, const Vec3& v, float r, int sides) {
  if (r <= 0) return {centre};
  std::vector<Vec3> ring;
  for (int i = 0; i < sides; ++i) {
    const float t = 2 * kPi * static_cast<float>(i) / static_cast<float>(sides);
    ring.push_back(centre + r * (std::cos(t) * u + std::sin(t) * v));
  }
  return ring;
}

float cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool inside_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, p - a) >= 0 && cross2(c - b, p - b) >= 0 && cross2(a - c, p - c) >= 0;
}

// Ear clipping of a counterclockwise simple polygon: triangles as index triples.
// Quadratic per ear, fine for the few dozen points of a profile; if no ear is found
// (a degenerate outline) the remaining vertices are fanned so it always terminates.
std::vector<std::array<std::uint32_t, 3>> triangulate(std::span<const Vec2> poly) {
  std::vector<std::uint32_t> left(poly.size());
  for (std::uint32_t i = 0; i < left.size(); ++i) left[i] = i;
  std::vector<std::array<std::uint32_t, 3>> out;
  while (left.size() > 3) {
    const std::size_t n = left.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const std::uint32_t a = left[(i + n - 1) % n], b = left[i], c = left[(i + 1) % n];
      if (cross2(poly[b] - poly[a], poly[c] - poly[b]) <= 0) continue;  // reflex or flat
      bool empty = true;
      for (std::size_t k = 0; k < n && empty; ++k) {
        const std::uint32_t q = left[k];
        if (q != a && q != b && q != c && inside_triangle(poly[q], poly[a], poly[b], poly[c])) empty = false;
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {
      for (std::size_t i = 1; i + 1 < left.size(); ++i) out.push_back({left[0], left[i], left[i + 1]});
      return out;
    }
  }
  if (left.size() == 3) out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace

Mesh box(const Vec3& centre, const Vec3& half, const Color& color) {
  return box(centre, half, Eigen::Matrix3f::Identity(), color);
}

Mesh box(const Vec3& centre, const Vec3& half, const Eigen::Matrix3f& rotation, const Color& color) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(), (i & 4) ? half.z() : -half.z());
    add_vertex(m, centre + rotation * corner);
  }
  // Faces as corner quads, each counterclockwise seen from outside.
  constexpr std::uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    add_triangle(m, f[0], f[1], f[2]);
    add_triangle(m, f[0], f[2], f[3]);
  }
  orient_outward(m);  // a mirroring rotation would turn it inside out
  paint(m, color);
  return m;
}

Mesh rounded_box(const Vec3& centre, const Vec3& half, float radius, int segments, const Color& color) {
  const auto outline = rounded_rect(half.x(), half.z(), radius, segments);
  std::vector<std::vector<Vec3>> rings(2);
  for (const auto& q : outline) {
    rings[0].push_back(centre + Vec3(q.x(), -half.y(), q.y()));
    rings[1].push_back(centre + Vec3(q.x(), half.y(), q.y()));
  }
  return skin(rings, false, color);
}

Mesh frustum(const Vec3& a, const Vec3& b, float ra, float rb, int sides, const Color& color) {
  const Vec3 d = (b - a).normalized();
  Vec3 u, v;
  basis(d, u, v);
  sides = std::max(sides, 3);
  return skin({circle(a, u, v, ra, sides), circle(b, u, v, rb, sides)}, false, color);
}

Mesh cylinder(const Vec3& a, const Vec3& b, float r, int sides, const Color& color) {
  return frustum(a, b, r, r, sides, color);
}

Mesh ellipsoid(const Vec3& centre, const Vec3& radii, const Color& color, int slices, int stacks) {
  slices = std::max(slices, 3);
  stacks = std::max(stacks, 2);
  std::vector<std::vector<Vec3>> rings;
  rings.push_back({centre - Vec3(0, radii.y(), 0)});
  for (int k = 1; k < stacks; ++k) {
    const float phi = -kPi / 2 + kPi * static_cast<float>(k) / static_cast<float>(stacks);
    std::vector<Vec3> ring;
    for (int i = 0; i < slices; ++i) {
      const float t = 2 * kPi * static_cast<float>(i) / static_cast<float>(slices);
      ring.push_back(centre + Vec3(radii.x() * std::cos(phi) * std::cos(t), radii.y() * std::sin(phi),
                                   radii.z() * std::cos(phi) * std::sin(t)));
    }
    rings.push_back(std::move(ring));
  }
  rings.push_back({centre + Vec3(0, radii.y(), 0)});
  return skin(rings, false, color);
}

Mesh sphere(const Vec3& centre, float r, const Color& color, int slices, int stacks) {
  return ellipsoid(centre, Vec3::Constant(r), color, slices, stacks);
}

Mesh torus(const Vec3& centre, const Vec3& axis, float major, float minor, const Color& color, int major_segments,
           int minor_segments) {
  const Vec3 a = axis.normalized();
  Vec3 u, v;
  basis(a, u, v);
  major_segments = std::max(major_segments, 3);
  minor_segments = std::max(minor_segments, 3);
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k < major_segments; ++k) {
    const float s = 2 * kPi * static_cast<float>(k) / static_cast<float>(major_segments);
    const Vec3 radial = std::cos(s) * u + std::sin(s) * v;
    rings.push_back(circle(centre + major * radial, a, radial, minor, minor_segments));
  }
  return skin(rings, true, color);
}

Mesh extrusion(std::span<const Vec2> polygon, float z0, float z1, const Color& color) {
  std::vector<Vec2> poly(polygon.begin(), polygon.end());
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) area += cross2(poly[i], poly[(i + 1) % poly.size()]);
  if (area < 0) std::reverse(poly.begin(), poly.end());
  if (z1 < z0) std::swap(z0, z1);
  Mesh m;
  const auto n = static_cast<std::uint32_t>(poly.size());
  for (const auto& q : poly) add_vertex(m, Vec3(q.x(), q.y(), z0));
  for (const auto& q : poly) add_vertex(m, Vec3(q.x(), q.y(), z1));
  // Counterclockwise in (p0, p1) is counterclockwise about +p2: the far cap keeps the
  // ear order, the near cap reverses it, and the walls run along the outline.
  for (const auto& t : triangulate(poly)) {
    add_triangle(m, t[0], t[2], t[1]);
    add_triangle(m, n + t[0], n + t[1], n + t[2]);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    add_triangle(m, i, j, n + j);
    add_triangle(m, i, n + j, n + i);
  }
  orient_outward(m);
  paint(m, color);
  return m;
}

Mesh tube(std::span<const Vec3> path, float r, int sides, const Color& color) {
  std::vector<Vec3> pts;
  for (const auto& p : path) {
    if (pts.empty() || (p - pts.back()).norm() > 1e-6f) pts.push_back(p);  // drop repeated points
  }
  if (pts.size() < 2) return {};
  sides = std::max(sides, 3);
  const std::size_t n = pts.size();
  std::vector<Vec3> dirs;
  for (std::size_t i = 0; i + 1 < n; ++i) dirs.push_back((pts[i + 1] - pts[i]).normalized());
  Vec3 u, v;
  basis(dirs[0], u, v);
  std::vector<std::vector<Vec3>> rings;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 din = dirs[i == 0 ? 0 : i - 1];
    const Vec3 dout = dirs[i + 1 == n ? n - 2 : i];
    Vec3 t = din + dout;
    t = t.norm() > 1e-6f ? t.normalized() : dout;
    // Parallel transport keeps the rings from twisting along the path.
    u = (u - u.dot(t) * t).normalized();
    v = t.cross(u);
    // A mitre: the ring in the bisecting plane is stretched across the bend.
    const Vec3 bend = dout - din;
    const float cos_half = std::clamp(t.dot(dout), 0.35f, 1.0f);
    const float stretch = 1.0f / cos_half - 1.0f;
    auto ring = circle(pts[i], u, v, r, sides);
    if (bend.norm() > 1e-6f) {
      const Vec3 b = bend.normalized();
      for (auto& q : ring) q += stretch * (q - pts[i]).dot(b) * b;
    }
    rings.push_back(std::move(ring));
  }
  return skin(rings, false, color);
}

Mesh loft(std::span<const std::vector<Vec3>> rings, const Color& color) {
  std::vector<std::vector<Vec3>> copy(rings.begin(), rings.end());
  if (copy.empty()) return {};
  return skin(copy, false, color);
}

Mesh lathe(std::span<const Vec2> profile, const Vec3& base, int sides, const Color& color) {
  sides = std::max(sides, 3);
  std::vector<std::vector<Vec3>> rings;
  for (const auto& q : profile) {
    rings.push_back(circle(base + Vec3(0, q.y(), 0), Vec3::UnitZ(), Vec3::UnitX(), q.x(), sides));
  }
  if (rings.empty()) return {};
  return skin(rings, false, color);
}

std::vector<Vec2> rounded_rect(float hx, float hy, float r, int segments) {
  r = std::clamp(r, 0.0f, 0.999f * std::min(hx, hy));
  if (r <= 0 || segments < 1) return {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)};
  std::vector<Vec2> out;
  const Vec2 centres[4] = {Vec2(hx - r, -hy + r), Vec2(hx - r, hy - r), Vec2(-hx + r, hy - r), Vec2(-hx + r, -hy + r)};
  for (int c = 0; c < 4; ++c) {
    for (int s = 0; s <= segments; ++s) {
      const float t = kPi / 2 * (static_cast<float>(c) - 1 + static_cast<float>(s) / static_cast<float>(segments));
      out.push_back(centres[c] + r * Vec2(std::cos(t), std::sin(t)));
    }
  }
  return out;
}

std::vector<Vec2> ellipse(float a, float b, int n) {
  std::vector<Vec2> out;
  n = std::max(n, 3);
  for (int i = 0; i < n; ++i) {
    const float t = 2 * kPi * static_cast<float>(i) / static_cast<float>(n);
    out.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  return out;
}

std::vector<Vec3> ring_at(float x, const Vec2& centre, std::span<const Vec2> outline) {
  std::vector<Vec3> ring;
  for (const auto& q : outline) ring.emplace_back(x, centre.y() + q.y(), centre.x() + q.x());
  return ring;
}

void transform(Mesh& mesh, const Eigen::Affine3f& t) {
  for (auto& p : mesh.vertices) p = t * p;
  if (t.linear().determinant() < 0) {
    for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
  }
}

Mesh transformed(Mesh mesh, const Eigen::Affine3f& t) {
  transform(mesh, t);
  return mesh;
}

Mesh mirrored_p2(Mesh mesh) {
  transform(mesh, Eigen::Affine3f(Eigen::Scaling(1.0f, 1.0f, -1.0f)));
  return mesh;
}

Eigen::Matrix3f rotation(const Vec3& axis, float degrees) {
  return Eigen::AngleAxisf(degrees * kPi / 180.0f, axis.normalized()).toRotationMatrix();
}

Bounds bounds(const Mesh& mesh) {
  Bounds b;
  if (mesh.vertices.empty()) return b;
  b.lo = b.hi = mesh.vertices.front();
  for (const auto& p : mesh.vertices) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

double signed_volume(const Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

}  // namespace ptn::data
