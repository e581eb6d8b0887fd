// The procedural families: valid, deterministic, varied, and oriented as docs/camera.md says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/synth/palette.h"
#include "trainer/data/synth/parts.h"
#include "trainer/data/synth/synth.h"

namespace ptn::data {
namespace {

constexpr int kSeeds = 50;

Vec3 normal_of(const Mesh& m, const std::array<std::uint32_t, 3>& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);  // length = 2 area
}

// Total area of upward-facing, nearly horizontal triangles per height bin of `bin`.
std::map<int, double> up_area_by_height(const Mesh& m, float bin) {
  std::map<int, double> out;
  for (const auto& t : m.triangles) {
    const Vec3 n = normal_of(m, t);
    if (n.norm() == 0 || n.y() < 0.95f * n.norm()) continue;
    out[static_cast<int>(std::floor(m.vertices[t[0]].y() / bin))] += 0.5 * n.norm();
  }
  return out;
}

// Mean position of the vertices of the triangles of one colour.
Vec3 colour_centroid(const Mesh& m, const Color& c, int* count = nullptr) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (!m.colors[i].isApprox(c, 1e-6f)) continue;
    for (const auto v : m.triangles[i]) sum += m.vertices[v], ++n;
  }
  if (count) *count = n;
  return n ? Vec3(sum / static_cast<float>(n)) : Vec3::Zero();
}

TEST(SynthFamiliesTest, CategoriesAreThePapersThirteenThenFiveOthers) {
  const auto all = synth_categories();
  ASSERT_EQ(all.size(), 18u);
  const std::vector<std::string_view> paper = {"airplane", "bench",     "cabinet",     "car",   "chair",
                                               "display",  "lamp",      "loudspeaker", "rifle", "sofa",
                                               "table",    "telephone", "vessel"};
  ASSERT_EQ(synth_paper_categories().size(), 13u);
  for (std::size_t i = 0; i < paper.size(); ++i) EXPECT_EQ(synth_paper_categories()[i], paper[i]);
  for (const auto name : {"bed", "bookshelf", "wardrobe", "motorbike", "train"}) {
    EXPECT_NE(std::find(all.begin() + 13, all.end(), std::string_view(name)), all.end()) << name;
  }
  for (const auto name : all) EXPECT_TRUE(is_synth_category(name));
  EXPECT_FALSE(is_synth_category("Chair"));
  EXPECT_FALSE(is_synth_category(""));
}

TEST(SynthFamiliesTest, UnknownCategoryThrowsListingTheKnownOnes) {
  try {
    synth_object("giraffe\nneck", 1);
    FAIL() << "no throw";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("giraffe?neck"), std::string::npos) << what;
    EXPECT_NE(what.find("chair"), std::string::npos) << what;
    EXPECT_NE(what.find("train"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(SynthFamiliesTest, EveryCategoryBuildsValidClosedMeshes) {
  for (const auto category : synth_categories()) {
    for (int seed = 0; seed < kSeeds; ++seed) {
      SCOPED_TRACE(std::string(category) + " seed " + std::to_string(seed));
      const Mesh m = synth_object(category, static_cast<std::uint64_t>(seed));
      ASSERT_FALSE(m.empty());
      ASSERT_EQ(m.colors.size(), m.triangles.size());
      ASSERT_LT(m.triangles.size(), 200000u);
      for (const auto& t : m.triangles) {
        for (const auto i : t) ASSERT_LT(i, m.vertices.size());
      }
      for (const auto& v : m.vertices) ASSERT_TRUE(v.allFinite());
      for (const auto& c : m.colors) ASSERT_TRUE((c.array() >= 0).all() && (c.array() <= 1).all());
      // Every part is closed, so every directed edge is matched by a reversed one.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
      for (const auto& t : m.triangles) {
        for (int k = 0; k < 3; ++k) edges[{t[k], t[(k + 1) % 3]}] += 1;
      }
      for (const auto& [e, n] : edges) {
        const auto back = edges.find({e.second, e.first});
        ASSERT_TRUE(back != edges.end() && back->second == n);
      }
      EXPECT_GT(signed_volume(m), 0.0);
      const Vec3 size = bounds(m).size();
      // Sane sizes in metres (phones to container ships), no flat or needle objects.
      EXPECT_GT(size.maxCoeff(), 0.1f);
      EXPECT_LT(size.maxCoeff(), 250.0f);
      EXPECT_GT(size.minCoeff(), 0.03f * size.maxCoeff());
      EXPECT_EQ(bounds(m).lo.y(), 0.0f);  // standing on the ground
    }
  }
}

TEST(SynthFamiliesTest, SameSeedSameBytesOtherSeedOtherMesh) {
  for (const auto category : synth_categories()) {
    SCOPED_TRACE(std::string(category));
    const Mesh a = synth_object(category, 12345), b = synth_object(category, 12345), c = synth_object(category, 12346);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    EXPECT_EQ(std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(a.triangles[0])), 0);
    EXPECT_EQ(std::memcmp(a.colors.data(), b.colors.data(), a.colors.size() * sizeof(Color)), 0);
    const bool same = a.vertices.size() == c.vertices.size() &&
                      std::memcmp(a.vertices.data(), c.vertices.data(), a.vertices.size() * sizeof(Vec3)) == 0;
    EXPECT_FALSE(same);
  }
}

TEST(SynthFamiliesTest, FamiliesVaryInPartsNotOnlyInSize) {
  // Part variants change the triangle count; at least 6 distinct counts in 50 seeds.
  for (const auto category : synth_categories()) {
    std::set<std::size_t> counts;
    for (int seed = 0; seed < kSeeds; ++seed)
      counts.insert(synth_object(category, static_cast<std::uint64_t>(seed)).triangles.size());
    EXPECT_GE(counts.size(), 6u) << category;
  }
}

TEST(SynthFamiliesTest, ChairSeatIsAtMidHeightAndItsBackAtPlusP0) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    const Mesh m = synth_object("chair", static_cast<std::uint64_t>(seed));
    const Bounds b = bounds(m);
    const float height = b.size().y();
    // The seat is the height with the most upward-facing area (2 cm bins).
    const auto areas = up_area_by_height(m, 0.02f);
    const auto seat =
        std::max_element(areas.begin(), areas.end(), [](auto& x, auto& y) { return x.second < y.second; });
    const float seat_y = 0.02f * static_cast<float>(seat->first + 1);
    EXPECT_GT(seat_y, 0.35f * height);
    EXPECT_LT(seat_y, 0.65f * height);
    // Above the arms (at most 0.28 m over the seat) only the back remains: behind the middle.
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (const auto& v : m.vertices) {
      if (v.y() > seat_y + 0.3f) sum += v, ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_GT(sum.x() / static_cast<float>(n), 0.5f * (b.lo.x() + b.hi.x()) + 0.1f * b.size().x());
  }
}

TEST(SynthFamiliesTest, TableTopIsItsHighestAndLargestFlatPart) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    const Mesh m = synth_object("table", static_cast<std::uint64_t>(seed));
    const auto areas = up_area_by_height(m, 0.005f);
    const auto largest =
        std::max_element(areas.begin(), areas.end(), [](auto& x, auto& y) { return x.second < y.second; });
    EXPECT_EQ(largest->first, areas.rbegin()->first);
    EXPECT_NEAR(0.005f * static_cast<float>(largest->first), bounds(m).hi.y(), 0.006f);
  }
}

TEST(SynthFamiliesTest, VehiclesAreLongAlongP0WithTheirFrontAtMinusP0) {
  const Color headlight = srgb(0.95f, 0.93f, 0.8f), taillight = srgb(0.7f, 0.05f, 0.05f);
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    for (const auto category : {"car", "motorbike"}) {
      const Mesh m = synth_object(category, static_cast<std::uint64_t>(seed));
      const Vec3 size = bounds(m).size();
      EXPECT_GT(size.x(), 1.5f * size.z()) << category;
      const float middle = 0.5f * (bounds(m).lo.x() + bounds(m).hi.x());
      int n = 0;
      EXPECT_LT(colour_centroid(m, headlight, &n).x() - middle, -0.15f * size.x()) << category;
      EXPECT_GT(n, 0);
      EXPECT_GT(colour_centroid(m, taillight, &n).x() - middle, 0.15f * size.x()) << category;
      EXPECT_GT(n, 0);
    }
    for (const auto category : {"airplane", "train", "vessel", "rifle"}) {
      const Vec3 size = bounds(synth_object(category, static_cast<std::uint64_t>(seed))).size();
      EXPECT_GT(size.x(), size.z()) << category;
    }
  }
}

TEST(SynthFamiliesTest, DisplayScreenFacesMinusP0) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    const Mesh m = synth_object("display", static_cast<std::uint64_t>(seed));
    int n = 0;
    const Vec3 screen_centre = colour_centroid(m, screen(), &n);
    ASSERT_GT(n, 0);
    Vec3 lo = Vec3::Constant(1e9f), hi = Vec3::Constant(-1e9f);
    Vec3 rest = Vec3::Zero();
    int others = 0;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      for (const auto v : m.triangles[i]) {
        if (m.colors[i].isApprox(screen(), 1e-6f)) {
          lo = lo.cwiseMin(m.vertices[v]), hi = hi.cwiseMax(m.vertices[v]);
        } else if (m.vertices[v].y() > screen_centre.y()) {
          rest += m.vertices[v], ++others;
        }
      }
    }
    // The screen is an upright sheet across p2, in front of the rest of the panel.
    EXPECT_LT(hi.x() - lo.x(), 0.01f);
    EXPECT_GT(hi.z() - lo.z(), 0.3f);
    EXPECT_LT(screen_centre.x(), rest.x() / static_cast<float>(others) - 0.005f);
  }
}

TEST(SynthFamiliesTest, BacksHeadsAndTailsPointToPlusP0) {
  // The highest point of a sofa (its back), a bed (its headboard), an airplane (its
  // fin) lies behind the middle; cabinets and wardrobes have their fronts at -p0.
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    for (const auto category : {"sofa", "bed", "airplane"}) {
      const Mesh m = synth_object(category, static_cast<std::uint64_t>(seed));
      const Bounds b = bounds(m);
      const auto top =
          std::max_element(m.vertices.begin(), m.vertices.end(), [](auto& p, auto& q) { return p.y() < q.y(); });
      EXPECT_GT(top->x(), 0.5f * (b.lo.x() + b.hi.x()) + 0.05f * b.size().x()) << category;
    }
    for (const auto category : {"cabinet", "wardrobe", "loudspeaker"}) {
      const Bounds b = bounds(synth_object(category, static_cast<std::uint64_t>(seed)));
      EXPECT_LT(b.lo.x() + b.hi.x(), -0.002f) << category;
    }
    // The wardrobe is the tall one, the cabinet the low one.
    const Vec3 w = bounds(synth_object("wardrobe", static_cast<std::uint64_t>(seed))).size();
    const Vec3 c = bounds(synth_object("cabinet", static_cast<std::uint64_t>(seed))).size();
    EXPECT_GT(w.y(), 1.6f);
    EXPECT_LT(c.y(), 1.25f);
    // A vessel's keel rises at the bow; a rifle is tall at its stock, thin at the muzzle.
    const Mesh v = synth_object("vessel", static_cast<std::uint64_t>(seed));
    const Bounds vb = bounds(v);
    float bow = 1e9f, stern = 1e9f;
    for (const auto& p : v.vertices) {
      if (p.x() < vb.lo.x() + 0.04f * vb.size().x()) bow = std::min(bow, p.y());
      if (p.x() > vb.hi.x() - 0.04f * vb.size().x()) stern = std::min(stern, p.y());
    }
    EXPECT_GT(bow, stern);
    const Mesh r = synth_object("rifle", static_cast<std::uint64_t>(seed));
    const Bounds rb = bounds(r);
    float front_lo = 1e9f, front_hi = -1e9f, back_lo = 1e9f, back_hi = -1e9f;
    for (const auto& p : r.vertices) {
      if (p.x() < rb.lo.x() + 0.08f * rb.size().x())
        front_lo = std::min(front_lo, p.y()), front_hi = std::max(front_hi, p.y());
      if (p.x() > rb.hi.x() - 0.08f * rb.size().x())
        back_lo = std::min(back_lo, p.y()), back_hi = std::max(back_hi, p.y());
    }
    EXPECT_GT(back_hi - back_lo, 2.0f * (front_hi - front_lo));
  }
}

}  // namespace
}  // namespace ptn::data
