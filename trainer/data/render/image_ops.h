// Image arithmetic for previews and for ptn-predict input: resize, RGB, fit to a square.
#pragma once

#include <cstdint>

#include "trainer/data/image.h"

namespace ptn::data {

// Resamples to width x height: area average along an axis that shrinks, bilinear (pixel
// centres aligned, edges clamped) along one that grows. Works on the stored 8-bit values.
Image resize_image(const Image& image, std::uint32_t width, std::uint32_t height);

// 3 channels: grey is replicated; grey+alpha and RGBA are composited on white.
Image to_rgb(const Image& image);

// For input that is not a dataset render: the bounding box of the non-white content
// (some channel below 245) is centred and scaled uniformly so that its longer side
// spans `fill` of the square, on white. An all-white image gives a white square.
// The default is about what objects normalised to [-1, 1]^3 fill in renders through the
// contained camera at elevation 30 (the whole cube 0.75 .. 0.86, a 2 x 1 x 1 box 0.61 .. 0.66).
Image fit_square(const Image& image, std::uint32_t size, double fill = 0.75);

}  // namespace ptn::data
