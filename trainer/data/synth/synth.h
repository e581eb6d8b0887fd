// Procedural shape families: the stand-in for ShapeNet when it cannot be downloaded.
// `ptn-data synth` makes training sets from these meshes.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "trainer/data/mesh.h"

namespace ptn::data {

// The 13 categories of the paper (airplane .. vessel), then the 5 out-of-category
// ones (bed, bookshelf, wardrobe, motorbike, train).
std::span<const std::string_view> synth_categories();
// The first 13 of synth_categories(): the paper's multi-category set.
std::span<const std::string_view> synth_paper_categories();
// The last 5: the paper's out-of-category set (bed, bookshelf, cabinet, motorbike, train),
// with wardrobe for cabinet, which the paper also counts among its 13 (docs/data.md).
std::span<const std::string_view> synth_unseen_categories();
// Whether `category` is one of synth_categories().
bool is_synth_category(std::string_view category);

// One random object of a category, coloured per part, in the volume frame of
// docs/camera.md: p1 up, its front towards -p0, standing on p1 = 0, in metres (not
// normalised). The same category and seed give a bit-identical mesh. Throws
// DataError naming the known categories for an unknown one.
Mesh synth_object(std::string_view category, std::uint64_t seed);

}  // namespace ptn::data
