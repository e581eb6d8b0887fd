// Linear light <-> 8-bit sRGB (IEC 61966-2-1), shared by the renderer and the image tools.
#pragma once

#include <cstdint>

namespace ptn::data {

// The 8-bit sRGB code nearest to linear value v in [0, 1] (clamped; NaN -> 0).
std::uint8_t linear_to_srgb8(float v);
// The linear value of an 8-bit sRGB code.
float srgb8_to_linear(std::uint8_t code);

}  // namespace ptn::data
