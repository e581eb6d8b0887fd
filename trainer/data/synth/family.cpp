#include "trainer/data/synth/family.h"

#include <algorithm>

namespace ptn::data::synth {
namespace {

// FNV-1a: a fixed, portable hash of a name (std::hash may differ between libraries).
std::uint64_t fnv1a(std::string_view text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

Rng Streams::operator()(std::string_view part) const {
  Rng root(seed_ ^ fnv1a(category_));
  return root.fork(fnv1a(part, fnv1a(category_) ^ 0x5bd1e995ULL));
}

std::uint32_t weighted(Rng& rng, std::initializer_list<double> weights) {
  double total = 0;
  for (const double w : weights) total += w;
  double x = rng.uniform() * total;
  std::uint32_t i = 0;
  for (const double w : weights) {
    if (x < w) return i;
    x -= w;
    ++i;
  }
  return i - 1;
}

Mesh plate(std::span<const Vec2> outline, float y0, float y1, const Color& color) {
  // Outline (a, b) = (p0, p2): the extrusion's (a, b, depth) becomes (a, depth, b), a
  // swap of two axes (a mirror), for which transform() flips the winding.
  Eigen::Matrix3f swap;
  swap << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.linear() = swap;
  return transformed(extrusion(outline, y0, y1, color), t);
}

Mesh panel(std::span<const Vec2> outline, float x0, float x1, const Color& color) {
  // Outline (a, b) = (p2, p1): (a, b, depth) -> (depth, b, a).
  Eigen::Matrix3f swap;
  swap << 0, 0, 1, 0, 1, 0, 1, 0, 0;
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.linear() = swap;
  return transformed(extrusion(outline, x0, x1, color), t);
}

Mesh beam(const Vec3& a, const Vec3& b, float half, const Color& color) { return beam(a, b, half, half, color); }

Mesh beam(const Vec3& a, const Vec3& b, float half_side, float half_other, const Color& color) {
  const Vec3 d = (b - a).normalized();
  Vec3 side = Vec3::UnitZ() - Vec3::UnitZ().dot(d) * d;
  if (side.norm() < 1e-3f) side = Vec3::UnitX() - Vec3::UnitX().dot(d) * d;
  side.normalize();
  Eigen::Matrix3f r;
  r.col(0) = d.cross(side);
  r.col(1) = d;
  r.col(2) = side;
  return box(0.5f * (a + b), Vec3(half_other, 0.5f * (b - a).norm(), half_side), r, color);
}

std::vector<Vec3> fillet(std::span<const Vec3> path, float radius, int segments) {
  if (path.size() < 3) return {path.begin(), path.end()};
  std::vector<Vec3> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Vec3 p = path[i];
    const Vec3 to_a = path[i - 1] - p, to_c = path[i + 1] - p;
    const float cut = std::min({radius, 0.45f * to_a.norm(), 0.45f * to_c.norm()});
    const Vec3 a = p + cut * to_a.normalized(), c = p + cut * to_c.normalized();
    // A quadratic Bezier with the corner as its control point.
    for (int k = 0; k <= segments; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(segments);
      out.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * p + t * t * c);
    }
  }
  out.push_back(path.back());
  return out;
}

}  // namespace ptn::data::synth
