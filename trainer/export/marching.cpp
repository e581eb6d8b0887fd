#include "trainer/export/marching.h"

#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "trainer/export/error.h"

namespace ptn::out {
namespace {

// Cube corners are 3-bit codes: bit 0 is +d, bit 1 is +h, bit 2 is +w.
using Ivec = std::array<int, 3>;
Ivec corner(int code) { return {code & 1, (code >> 1) & 1, (code >> 2) & 1}; }
Ivec sub(Ivec a, Ivec b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Ivec cross(Ivec a, Ivec b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
int dot(Ivec a, Ivec b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The Kuhn split: tetrahedron t walks from corner 0 to corner 7 along axes kPerms[t][0], [1], [2].
constexpr int kPerms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
std::array<int, 4> tetrahedron(std::size_t t) {
  const int a = 1 << kPerms[t][0], b = a | (1 << kPerms[t][1]);
  return {0, a, b, 7};
}

// An edge of a tetrahedron as two cube-corner codes, the lower first (lower & upper == lower).
using Edge = std::pair<int, int>;
Edge edge(int a, int b) { return (a & b) == a ? Edge{a, b} : Edge{b, a}; }

// The triangles (as edges carrying their vertices) of each Kuhn tetrahedron for each set of
// inside corners, oriented once here from exact integer geometry, so the loop needs no tests.
struct Case {
  int count = 0;        // 0, 1 or 2 triangles
  Edge tri[2][3] = {};  // counterclockwise seen from outside
};
using CaseTable = std::array<std::array<Case, 16>, 6>;

// Orders the polygon on `edges` (3 or 4, cyclic) so that it faces away from the inside corners.
void orient(std::vector<Edge>& poly, const std::array<int, 4>& corners, int inside_mask) {
  // Twice the edge midpoints, exact in integers; their polygon is never degenerate.
  auto mid = [](Edge e) {
    const Ivec a = corner(e.first), b = corner(e.second);
    return Ivec{a[0] + b[0], a[1] + b[1], a[2] + b[2]};
  };
  const Ivec normal = cross(sub(mid(poly[1]), mid(poly[0])), sub(mid(poly[2]), mid(poly[0])));
  // From the inside corners' centroid to the outside ones', scaled by both counts.
  Ivec sum_in{}, sum_out{};
  int n_in = 0;
  for (int k = 0; k < 4; ++k) {
    Ivec& s = (inside_mask >> k) & 1 ? sum_in : sum_out;
    n_in += (inside_mask >> k) & 1;
    const Ivec c = corner(corners[static_cast<std::size_t>(k)]);
    for (int a = 0; a < 3; ++a) s[static_cast<std::size_t>(a)] += c[static_cast<std::size_t>(a)];
  }
  Ivec outward{};
  for (std::size_t a = 0; a < 3; ++a) outward[a] = n_in * sum_out[a] - (4 - n_in) * sum_in[a];
  if (dot(normal, outward) < 0) std::swap(poly[1], poly[poly.size() - 1]);
}

CaseTable make_cases() {
  CaseTable table{};
  for (std::size_t t = 0; t < 6; ++t) {
    const std::array<int, 4> corners = tetrahedron(t);
    for (int mask = 1; mask < 15; ++mask) {
      std::vector<int> in, out;
      for (std::size_t k = 0; k < 4; ++k) ((mask >> k) & 1 ? in : out).push_back(corners[k]);
      std::vector<Edge> poly;
      if (in.size() == 2) {  // a quadrilateral, cyclic around the tetrahedron
        poly = {edge(in[0], out[0]), edge(in[0], out[1]), edge(in[1], out[1]), edge(in[1], out[0])};
      } else {  // one corner apart from the other three
        const std::vector<int>& lone = in.size() == 1 ? in : out;
        const std::vector<int>& rest = in.size() == 1 ? out : in;
        for (int r : rest) poly.push_back(edge(lone[0], r));
      }
      orient(poly, corners, mask);
      Case& c = table[t][static_cast<std::size_t>(mask)];
      c.count = poly.size() == 4 ? 2 : 1;
      for (int k = 0; k < 3; ++k) c.tri[0][k] = poly[static_cast<std::size_t>(k)];
      if (c.count == 2) c.tri[1][0] = poly[0], c.tri[1][1] = poly[2], c.tri[1][2] = poly[3];
    }
  }
  return table;
}

class Marcher {
 public:
  Marcher(std::span<const float> values, std::uint32_t n, float iso) : values_(values), n_(n), iso_(iso) {}

  data::Mesh run() {
    static const CaseTable cases = make_cases();
    const int n = static_cast<int>(n_);
    // Cubes with lower corner -1 .. N-1 span the zero padding on every side.
    for (int d = -1; d < n; ++d)
      for (int h = -1; h < n; ++h)
        for (int w = -1; w < n; ++w) {
          std::array<float, 8> v;
          int inside = 0;
          for (int c = 0; c < 8; ++c) {
            v[static_cast<std::size_t>(c)] = value(d + (c & 1), h + ((c >> 1) & 1), w + ((c >> 2) & 1));
            inside += v[static_cast<std::size_t>(c)] > iso_;
          }
          if (inside == 0 || inside == 8) continue;
          for (std::size_t t = 0; t < 6; ++t) {
            const std::array<int, 4> corners = tetrahedron(t);
            int mask = 0;
            for (std::size_t k = 0; k < 4; ++k) mask |= int(v[static_cast<std::size_t>(corners[k])] > iso_) << k;
            const Case& c = cases[t][static_cast<std::size_t>(mask)];
            for (int i = 0; i < c.count; ++i) add_triangle(c.tri[i], {d, h, w}, v);
          }
        }
    return std::move(mesh_);
  }

 private:
  // The value at padded grid point (d, h, w): zero outside 0 .. N-1, NaN as zero.
  float value(int d, int h, int w) const {
    const int n = static_cast<int>(n_);
    if (d < 0 || h < 0 || w < 0 || d >= n || h >= n || w >= n) return 0.0f;
    const float v = values_[(std::size_t(d) * n_ + std::size_t(h)) * n_ + std::size_t(w)];
    return std::isnan(v) ? 0.0f : v;
  }

  void add_triangle(const Edge (&tri)[3], Ivec base, const std::array<float, 8>& v) {
    std::array<std::uint32_t, 3> ids;
    for (std::size_t k = 0; k < 3; ++k) ids[k] = vertex(tri[k], base, v);
    mesh_.triangles.push_back(ids);
  }

  // The vertex on an edge, made once: keyed by its lower grid point and direction, and always
  // interpolated from the lower end, so every cube sharing the edge gets the same one.
  std::uint32_t vertex(Edge e, Ivec base, const std::array<float, 8>& v) {
    const Ivec lo = corner(e.first);
    const std::uint64_t stride = n_ + 2;
    const std::uint64_t cell =
        (std::uint64_t(base[0] + lo[0] + 1) * stride + std::uint64_t(base[1] + lo[1] + 1)) * stride +
        std::uint64_t(base[2] + lo[2] + 1);
    const auto [it, fresh] = ids_.try_emplace(cell * 8 + std::uint64_t(e.second ^ e.first),
                                              static_cast<std::uint32_t>(mesh_.vertices.size()));
    if (fresh) {
      const double va = v[static_cast<std::size_t>(e.first)], vb = v[static_cast<std::size_t>(e.second)];
      const double t = (double(iso_) - va) / (vb - va);  // one end is inside, the other not: vb != va
      const Ivec hi = corner(e.second);
      Eigen::Vector3f p;
      const double scale = 2.0 / (double(n_) - 1.0);
      for (int a = 0; a < 3; ++a) {
        const double i = base[a] + lo[a] + t * (hi[a] - lo[a]);
        p[a] = static_cast<float>(i * scale - 1.0);
      }
      mesh_.vertices.push_back(p);
    }
    return it->second;
  }

  std::span<const float> values_;
  std::uint32_t n_;
  float iso_;
  data::Mesh mesh_;
  std::unordered_map<std::uint64_t, std::uint32_t> ids_;
};

}  // namespace

data::Mesh marching_cubes(std::span<const float> values, std::uint32_t n, float iso) {
  if (n < 2 || n > 1024) throw ExportError("marching cubes: N = " + std::to_string(n) + " is not in 2 .. 1024");
  if (values.size() != std::size_t{n} * n * n)
    throw ExportError("marching cubes: " + std::to_string(values.size()) + " values for N = " + std::to_string(n));
  // The zero padding must be outside, or the surface would not close.
  if (!(iso > 0.0f) || !std::isfinite(iso)) throw ExportError("marching cubes: iso level must be positive");
  return Marcher(values, n, iso).run();
}

}  // namespace ptn::out
