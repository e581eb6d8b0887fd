// Shared by the family files: the builders of each category and the small helpers
// they use. Internal to trainer/data/synth.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>

#include "trainer/data/rng.h"
#include "trainer/data/synth/palette.h"
#include "trainer/data/synth/parts.h"

namespace ptn::data::synth {

// Independent random streams per named part: a stream depends only on the category,
// the seed and the part's name, so a variant drawn for one part never shifts the
// draws of another.
class Streams {
 public:
  Streams(std::string_view category, std::uint64_t seed) : category_(category), seed_(seed) {}
  // The stream of one part.
  Rng operator()(std::string_view part) const;

 private:
  std::string_view category_;
  std::uint64_t seed_;
};

// A float uniform in [lo, hi).
inline float uni(Rng& rng, float lo, float hi) { return static_cast<float>(rng.uniform(lo, hi)); }
// An index drawn with the given relative weights.
std::uint32_t weighted(Rng& rng, std::initializer_list<double> weights);

// Adds a part to an object.
inline void add(Mesh& object, const Mesh& part) { object.append(part); }
// Adds a part and its mirror image across p2 = 0 (left and right).
inline void add_pair(Mesh& object, const Mesh& part) {
  object.append(part);
  object.append(mirrored_p2(part));
}
// A flat plate: an outline in the horizontal (p0, p2) plane, from height y0 to y1.
Mesh plate(std::span<const Vec2> outline, float y0, float y1, const Color& color);
// A thin panel: an outline in the vertical (p2, p1) plane, from depth x0 to x1 along p0.
Mesh panel(std::span<const Vec2> outline, float x0, float x1, const Color& color);

// A square-section beam of half width `half` from a to b (a leg, a spoke, a slat),
// its sides turned to face p2 as far as its direction allows.
Mesh beam(const Vec3& a, const Vec3& b, float half, const Color& color);
// A beam with a rectangular section: `half_side` along the side direction, `half_other` across.
Mesh beam(const Vec3& a, const Vec3& b, float half_side, float half_other, const Color& color);
// The polyline with every inner corner replaced by a curve of about `radius`.
std::vector<Vec3> fillet(std::span<const Vec3> path, float radius, int segments = 4);

// The families; each returns the object standing on p1 = 0, its front towards -p0.
Mesh airplane(const Streams& s);
Mesh bench(const Streams& s);
Mesh cabinet(const Streams& s);
Mesh car(const Streams& s);
Mesh chair(const Streams& s);
Mesh display(const Streams& s);
Mesh lamp(const Streams& s);
Mesh loudspeaker(const Streams& s);
Mesh rifle(const Streams& s);
Mesh sofa(const Streams& s);
Mesh table(const Streams& s);
Mesh telephone(const Streams& s);
Mesh vessel(const Streams& s);
Mesh bed(const Streams& s);
Mesh bookshelf(const Streams& s);
Mesh wardrobe(const Streams& s);
Mesh motorbike(const Streams& s);
Mesh train(const Streams& s);

}  // namespace ptn::data::synth
