// Exact overlap of a triangle and an axis-aligned box by separating axes
// (Akenine-Moeller's 13 axes), closed sets: touching counts as overlapping.
#pragma once

#include <Eigen/Core>

namespace ptn::data {

// True if triangle (a, b, c) meets the closed box of the given centre and half sizes.
// Degenerate triangles (segments, points) are handled exactly too.
bool triangle_box_overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& centre, const Eigen::Vector3d& half);

}  // namespace ptn::data
